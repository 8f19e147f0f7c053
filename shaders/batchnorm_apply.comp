#version 450
#extension GL_GOOGLE_include_directive : require
// The last step of a split BatchNorm training forward: y = (x - mean) * gamma * invstd + beta
// elementwise (grid-stride over N*C*S), with the statistics batchnorm_finalize.comp saved.
#include "batchnorm_split_push.h"

layout(local_size_x = 256) in;
layout(binding = 0) readonly buffer X { float x[]; };
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(binding = 2) readonly buffer Gamma { float gamma[]; };
layout(binding = 3) readonly buffer Beta { float beta[]; };
layout(binding = 4) readonly buffer Saved { float saved[]; };  // mean[C] then invstd[C]

void main() {
  uint total = p.batch * p.channels * p.spatial;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < total; i += stride) {
    uint c = (i / p.spatial) % p.channels;
    float mean = saved[p.offset_saved + c];
    float scale = gamma[p.offset_gamma + c] * saved[p.offset_saved + p.channels + c];
    y[p.offset_y + i] = (x[p.offset_x + i] - mean) * scale + beta[p.offset_beta + c];
  }
}
