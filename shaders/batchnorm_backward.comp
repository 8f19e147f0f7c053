#version 450
// Training-mode BatchNorm backward through the batch statistics, one workgroup per
// channel. With xhat = (x - mean) * invstd and M = N*S:
//   dbeta = sum dy,  dgamma = sum dy * xhat,
//   dx = gamma * invstd * (dy - dbeta / M - xhat * dgamma / M).
// dgamma and dbeta are added to their gradients (parameter gradients always accumulate);
// dx is written, or added when ACCUMULATE.
#extension GL_GOOGLE_include_directive : require
#include "workgroup_sum.glsl"

layout(local_size_x = WORKGROUP_SUM_WIDTH) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) readonly buffer X { float x[]; };
layout(binding = 1) readonly buffer DY { float dy[]; };
layout(binding = 2) readonly buffer Gamma { float gamma[]; };
layout(binding = 3) readonly buffer Saved { float saved[]; };  // mean[C] then invstd[C]
layout(binding = 4) buffer DX { float dx[]; };
layout(binding = 5) buffer DGamma { float dgamma[]; };
layout(binding = 6) buffer DBeta { float dbeta[]; };
#include "batchnorm_backward_push.h"
#include "batchnorm_layout.glsl"


void main() {
  uint c = gl_WorkGroupID.x;
  uint l = gl_LocalInvocationID.x;
  uint count = p.batch * p.spatial;
  float mean = saved[p.offset_saved + c];
  float invstd = saved[p.offset_saved + p.channels + c];
  vec2 s = vec2(0.0);  // (sum dy, sum dy * xhat)
  for (uint m = l; m < count; m += WORKGROUP_SUM_WIDTH) {
    uint i = channel_element(c, m);
    float g = dy[p.offset_dy + i];
    s += vec2(g, g * (x[p.offset_x + i] - mean) * invstd);
  }
  vec2 total = workgroup_sum2(s);
  if (l == 0) {
    dbeta[p.offset_dbeta + c] += total.x;
    dgamma[p.offset_dgamma + c] += total.y;
  }
  float k = gamma[p.offset_gamma + c] * invstd;
  float mean_dy = total.x / float(count);
  float mean_dy_xhat = total.y / float(count);
  for (uint m = l; m < count; m += WORKGROUP_SUM_WIDTH) {
    uint i = channel_element(c, m);
    float xhat = (x[p.offset_x + i] - mean) * invstd;
    float g = k * (dy[p.offset_dy + i] - mean_dy - xhat * mean_dy_xhat);
    uint o = p.offset_dx + i;
    dx[o] = ACCUMULATE ? dx[o] + g : g;
  }
}
