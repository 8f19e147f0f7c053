#version 450
#extension GL_GOOGLE_include_directive : require
// One SGD step over a flat parameter buffer, as torch.optim.SGD (dampening 0, no
// Nesterov): g = grad + weight_decay * param; with MOMENTUM, b = g on the first step and
// b = momentum * b + g after it, and g = b; then param -= lr * g. The step t and lr come
// from a small host-written buffer so one recorded dispatch serves every step; t == 0
// (never advanced) leaves all unchanged. Without MOMENTUM binding 2 is unused.
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool MOMENTUM = false;
layout(binding = 0) buffer Param { float param[]; };
layout(binding = 1) uniform samplerBuffer Grad;
layout(binding = 2) buffer Momentum { float buf[]; };
layout(binding = 3) readonly buffer Step {
  uint t;
  float lr;
} step;
#include "sgd_push.h"
#include "texel_reads.glsl"

void main() {
  if (step.t == 0) return;
  float lr = step.lr;
  bool first = step.t == 1;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float w = param[p.offset_param + i];
    float g = read_float(Grad, p.offset_grad + i) + p.weight_decay * w;
    if (MOMENTUM) {
      uint ib = p.offset_buf + i;
      g = first ? g : p.momentum * buf[ib] + g;
      buf[ib] = g;
    }
    param[p.offset_param + i] = w - lr * g;
  }
}
