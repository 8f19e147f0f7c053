#version 450
#extension GL_GOOGLE_include_directive : require
// One Adam step over a flat parameter buffer, as torch.optim.Adam (no amsgrad):
//   g = grad + weight_decay * param
//   m = beta1 * m + (1 - beta1) * g;  v = beta2 * v + (1 - beta2) * g^2
//   param -= step_size * m / (sqrt(v) / sqrt(1 - beta2^t) + eps),  step_size = lr / (1 - beta1^t)
// The step t and the values that depend on it are read from a small host-written buffer,
// so one recorded dispatch serves every step; t == 0 (never advanced) leaves all unchanged.
layout(local_size_x = 256) in;
layout(binding = 0) buffer Param { float param[]; };
layout(binding = 1) readonly buffer Grad { float grad[]; };
layout(binding = 2) buffer M { float m[]; };
layout(binding = 3) buffer V { float v[]; };
layout(binding = 4) readonly buffer Step {
  uint t;
  float step_size;
  float bias_correction2_sqrt;
} step;
#include "adam_push.h"

void main() {
  if (step.t == 0) return;
  float step_size = step.step_size;
  float bc2_sqrt = step.bias_correction2_sqrt;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float w = param[p.offset_param + i];
    float g = grad[p.offset_grad + i] + p.weight_decay * w;
    float mi = p.beta1 * m[p.offset_m + i] + p.one_minus_beta1 * g;
    float vi = p.beta2 * v[p.offset_v + i] + p.one_minus_beta2 * g * g;
    m[p.offset_m + i] = mi;
    v[p.offset_v + i] = vi;
    param[p.offset_param + i] = w - step_size * mi / (sqrt(vi) / bc2_sqrt + p.eps);
  }
}
