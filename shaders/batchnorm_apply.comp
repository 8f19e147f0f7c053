#version 450
#extension GL_GOOGLE_include_directive : require
// The last step of a split BatchNorm training forward: y = (x - mean) * gamma * invstd + beta
// elementwise (grid-stride over N*C*S), with the statistics batchnorm_finalize.comp saved.
#include "batchnorm_split_push.h"
#include "texel_reads.glsl"

layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(binding = 2) uniform samplerBuffer Gamma;
layout(binding = 3) uniform samplerBuffer Beta;
layout(binding = 4) uniform samplerBuffer Saved;  // mean[C] then invstd[C]

void main() {
  uint total = p.batch * p.channels * p.spatial;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < total; i += stride) {
    uint c = (i / p.spatial) % p.channels;
    float mean = read_float(Saved, p.offset_saved + c);
    float scale =
        read_float(Gamma, p.offset_gamma + c) * read_float(Saved, p.offset_saved + p.channels + c);
    float shift = read_float(Beta, p.offset_beta + c);
    y[p.offset_y + i] = (read_float(X, p.offset_x + i) - mean) * scale + shift;
  }
}
