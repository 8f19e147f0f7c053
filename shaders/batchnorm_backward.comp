#version 450
// Training-mode BatchNorm backward through the batch statistics, one workgroup per
// channel. With xhat = (x - mean) * invstd and M = N*S:
//   dbeta = sum dy,  dgamma = sum dy * xhat,
//   dx = gamma * invstd * (dy - dbeta / M - xhat * dgamma / M).
// dgamma and dbeta are added to their gradients (parameter gradients always accumulate);
// dx is written, or added when ACCUMULATE. Four values per access where the spatial size
// and the offsets allow, as in batchnorm.comp.
#extension GL_GOOGLE_include_directive : require
#include "workgroup_sum.glsl"

layout(local_size_x = WORKGROUP_SUM_WIDTH) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) uniform samplerBuffer X4;
layout(binding = 1) uniform samplerBuffer DY4;
layout(binding = 2) uniform samplerBuffer Gamma;
layout(binding = 3) uniform samplerBuffer Saved;  // mean[C] then invstd[C]
layout(binding = 4) buffer DX { float dx[]; };
layout(binding = 4) buffer DX4 { vec4 dx4[]; };
layout(binding = 5) buffer DGamma { float dgamma[]; };
layout(binding = 6) buffer DBeta { float dbeta[]; };
#include "batchnorm_backward_push.h"
#include "batchnorm_layout.glsl"
#include "quads.glsl"


void main() {
  uint c = gl_WorkGroupID.x;
  uint l = gl_LocalInvocationID.x;
  uint count = p.batch * p.spatial;
  uint quads = quads_of(count, p.offset_x | p.offset_dy | p.offset_dx | p.spatial);
  const uint W = WORKGROUP_SUM_WIDTH;
  float mean = read_float(Saved, p.offset_saved + c);
  float invstd = read_float(Saved, p.offset_saved + p.channels + c);
  vec2 s = vec2(0.0);  // (sum dy, sum dy * xhat)
  for (uint q = l; q < quads; q += W) {
    uint i = channel_element(c, 4 * q);
    vec4 g = texelFetch(DY4, int((p.offset_dy + i) / 4));
    vec4 xhat = (texelFetch(X4, int((p.offset_x + i) / 4)) - mean) * invstd;
    s += vec2((g.x + g.y) + (g.z + g.w), dot(g, xhat));
  }
  for (uint m = 4 * quads + l; m < count; m += W) {
    uint i = channel_element(c, m);
    float g = read_quad_float(DY4, p.offset_dy + i);
    s += vec2(g, g * (read_quad_float(X4, p.offset_x + i) - mean) * invstd);
  }
  vec2 total = workgroup_sum2(s);
  if (l == 0) {
    dbeta[p.offset_dbeta + c] += total.x;
    dgamma[p.offset_dgamma + c] += total.y;
  }
  float k = read_float(Gamma, p.offset_gamma + c) * invstd;
  float mean_dy = total.x / float(count);
  float mean_dy_xhat = total.y / float(count);
  for (uint q = l; q < quads; q += W) {
    uint i = channel_element(c, 4 * q);
    vec4 xhat = (texelFetch(X4, int((p.offset_x + i) / 4)) - mean) * invstd;
    vec4 g = k * (texelFetch(DY4, int((p.offset_dy + i) / 4)) - mean_dy - xhat * mean_dy_xhat);
    uint o = (p.offset_dx + i) / 4;
    dx4[o] = ACCUMULATE ? dx4[o] + g : g;
  }
  for (uint m = 4 * quads + l; m < count; m += W) {
    uint i = channel_element(c, m);
    float xhat = (read_quad_float(X4, p.offset_x + i) - mean) * invstd;
    float g = k * (read_quad_float(DY4, p.offset_dy + i) - mean_dy - xhat * mean_dy_xhat);
    uint o = p.offset_dx + i;
    dx[o] = ACCUMULATE ? dx[o] + g : g;
  }
}
