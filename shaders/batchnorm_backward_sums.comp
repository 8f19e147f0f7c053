#version 450
#extension GL_GOOGLE_include_directive : require
// The first step of a split BatchNorm backward: workgroup (c, s) sums over stretch s of
// channel c (as in batchnorm_stats.comp) the two reductions of the backward pass,
//   partial[s * 2C + c] = sum dy,  partial[s * 2C + C + c] = sum dy * xhat,
// with xhat = (x - mean) * invstd from the saved statistics; reduce_partials.comp adds the
// stretches in split order and batchnorm_backward_apply.comp uses the totals.
#include "batchnorm_split_push.h"
#include "batchnorm_layout.glsl"
#include "workgroup_sum.glsl"
#include "texel_reads.glsl"

layout(local_size_x = WORKGROUP_SUM_WIDTH) in;
layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) uniform samplerBuffer DY;
layout(binding = 2) uniform samplerBuffer Saved;  // mean[C] then invstd[C]
layout(binding = 3) writeonly buffer Partials { float partial[]; };

void main() {
  uint c = gl_WorkGroupID.x, s = gl_WorkGroupID.y;
  uint l = gl_LocalInvocationID.x;
  uint count = p.batch * p.spatial;
  uint begin = s * p.chunk, end = min(begin + p.chunk, count);
  float mean = read_float(Saved, p.offset_saved + c);
  float invstd = read_float(Saved, p.offset_saved + p.channels + c);
  vec2 sum = vec2(0.0);
  for (uint m = begin + l; m < end; m += WORKGROUP_SUM_WIDTH) {
    uint i = channel_element(c, m);
    float g = read_float(DY, p.offset_dy + i);
    sum += vec2(g, g * (read_float(X, p.offset_x + i) - mean) * invstd);
  }
  vec2 total = workgroup_sum2(sum);
  if (l == 0) {
    partial[s * 2 * p.channels + c] = total.x;
    partial[s * 2 * p.channels + p.channels + c] = total.y;
  }
}
