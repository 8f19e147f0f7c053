#version 450
#extension GL_GOOGLE_include_directive : require
// The first step of split BatchNorm statistics (training forward, channels too few to keep
// the device busy one workgroup each): workgroup (c, s) takes stretch s of channel c's N*S
// values, [s * chunk, min((s + 1) * chunk, N*S)), and writes its mean and its sum of squared
// deviations from that mean (two passes, as the unsplit kernel does):
//   partial[s * C + c] = mean_s,  partial[(splits + s) * C + c] = M2_s.
// batchnorm_finalize.comp combines the stretches in a fixed order.
#include "batchnorm_split_push.h"
#include "batchnorm_layout.glsl"
#include "workgroup_sum.glsl"
#include "texel_reads.glsl"

layout(local_size_x = WORKGROUP_SUM_WIDTH) in;
layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) writeonly buffer Partials { float partial[]; };

void main() {
  uint c = gl_WorkGroupID.x, s = gl_WorkGroupID.y;
  uint l = gl_LocalInvocationID.x;
  uint count = p.batch * p.spatial;
  uint begin = s * p.chunk, end = min(begin + p.chunk, count);
  float sum = 0.0;
  for (uint m = begin + l; m < end; m += WORKGROUP_SUM_WIDTH)
    sum += read_float(X, p.offset_x + channel_element(c, m));
  float mean = workgroup_sum(sum) / float(end - begin);
  float q = 0.0;
  for (uint m = begin + l; m < end; m += WORKGROUP_SUM_WIDTH) {
    float d = read_float(X, p.offset_x + channel_element(c, m)) - mean;
    q += d * d;
  }
  float m2 = workgroup_sum(q);
  if (l == 0) {
    partial[s * p.channels + c] = mean;
    partial[(p.splits + s) * p.channels + c] = m2;
  }
}
