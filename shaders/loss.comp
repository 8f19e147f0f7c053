#version 450
// Mean-reduced losses of a prediction against a target; each workgroup takes a fixed
// stretch of `chunk` elements and reduces its terms in a fixed order (deterministic, no
// atomics). Unsplit (one workgroup) it writes the value itself; SPLIT, workgroup s stores
// its share of the value in element s of a scratch buffer bound as `value`, and
// reduce_partials.comp adds the shares in order. The loss value
// scale * (sum of terms) / terms is written to value[offset_value] (added when ADD_VALUE,
// so two halves of a loss can share one element), and weight * d(value)/d(pred) is added
// to grad.
//   L1                   terms |pred - target| over all elements
//   MSE                  (pred - target)^2
//   VELOCITY_L1          |(pred[t+1] - pred[t]) - (target[t+1] - target[t])| along the last
//                        axis (length `time`); each element gathers the two it is part of
//   FIRST_FRAME_L1       |pred[r, 0] - target[r]|: pred rows x time, target a vector of rows
//   SQUARED_TO_CONSTANT  (pred - constant)^2 (least-squares GAN terms; target unused)
#extension GL_GOOGLE_include_directive : require
#include "workgroup_sum.glsl"

layout(local_size_x = WORKGROUP_SUM_WIDTH) in;
layout(constant_id = 0) const uint MODE = 0;
layout(constant_id = 1) const bool ADD_VALUE = false;
layout(constant_id = 2) const bool SPLIT = false;
const uint L1 = 0, MSE = 1, VELOCITY_L1 = 2, FIRST_FRAME_L1 = 3, SQUARED_TO_CONSTANT = 4;

layout(binding = 0) uniform samplerBuffer Pred;
layout(binding = 1) uniform samplerBuffer Target;
layout(binding = 2) buffer Value { float value[]; };
layout(binding = 3) buffer Grad { float grad[]; };
#include "loss_push.h"
#include "texel_reads.glsl"

void main() {
  uint l = gl_LocalInvocationID.x;
  float per_term = p.scale / float(p.terms);
  float k = p.weight * per_term;
  float s = 0.0;
  uint begin = gl_WorkGroupID.x * p.chunk, end = min(p.count, begin + p.chunk);
  for (uint i = begin + l; i < end; i += WORKGROUP_SUM_WIDTH) {
    uint ip = p.offset_pred + i, it = p.offset_target + i, ig = p.offset_grad + i;
    if (MODE == L1) {
      float d = read_float(Pred, ip) - read_float(Target, it);
      s += abs(d);
      grad[ig] += k * sign(d);
    } else if (MODE == MSE || MODE == SQUARED_TO_CONSTANT) {
      float d = read_float(Pred, ip) - (MODE == MSE ? read_float(Target, it) : p.constant);
      s += d * d;
      grad[ig] += k * 2.0 * d;
    } else if (MODE == VELOCITY_L1) {
      uint t = i % p.time;
      float g = 0.0;
      if (t + 1 < p.time) {
        float v = (read_float(Pred, ip + 1) - read_float(Pred, ip)) -
                  (read_float(Target, it + 1) - read_float(Target, it));
        s += abs(v);
        g -= sign(v);
      }
      if (t > 0)
        g += sign((read_float(Pred, ip) - read_float(Pred, ip - 1)) -
                  (read_float(Target, it) - read_float(Target, it - 1)));
      grad[ig] += k * g;
    } else {  // FIRST_FRAME_L1: i is a row
      uint e = i * p.time;
      float d = read_float(Pred, p.offset_pred + e) - read_float(Target, it);
      s += abs(d);
      grad[p.offset_grad + e] += k * sign(d);
    }
  }
  float total = workgroup_sum(s);
  if (l == 0) {
    float v = total * per_term;
    if (SPLIT)
      value[gl_WorkGroupID.x] = v;
    else
      value[p.offset_value] = ADD_VALUE ? value[p.offset_value] + v : v;
  }
}
