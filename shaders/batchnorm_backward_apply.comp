#version 450
#extension GL_GOOGLE_include_directive : require
// The last step of a split BatchNorm backward, elementwise (grid-stride over N*C*S) with the
// channel totals of batchnorm_backward_sums.comp (sum dy, then sum dy * xhat, C each):
//   dx = gamma * invstd * (dy - sum dy / M - xhat * sum (dy xhat) / M),
// written or added (ACCUMULATE); the first C invocations add the totals to dbeta and dgamma
// (parameter gradients always accumulate), as batchnorm_backward.comp does unsplit.
#include "batchnorm_split_push.h"
#include "texel_reads.glsl"

layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) uniform samplerBuffer DY;
layout(binding = 2) uniform samplerBuffer Gamma;
layout(binding = 3) uniform samplerBuffer Saved;  // mean[C] then invstd[C]
layout(binding = 4) uniform samplerBuffer Totals;
layout(binding = 5) buffer DX { float dx[]; };
layout(binding = 6) buffer DGamma { float dgamma[]; };
layout(binding = 7) buffer DBeta { float dbeta[]; };

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint c = gl_GlobalInvocationID.x; c < p.channels; c += stride) {
    dbeta[p.offset_dbeta + c] += read_float(Totals, c);
    dgamma[p.offset_dgamma + c] += read_float(Totals, p.channels + c);
  }
  uint total = p.batch * p.channels * p.spatial;
  float count = float(p.batch * p.spatial);
  for (uint i = gl_GlobalInvocationID.x; i < total; i += stride) {
    uint c = (i / p.spatial) % p.channels;
    float mean = read_float(Saved, p.offset_saved + c);
    float invstd = read_float(Saved, p.offset_saved + p.channels + c);
    float xhat = (read_float(X, p.offset_x + i) - mean) * invstd;
    float g = read_float(Gamma, p.offset_gamma + c) * invstd *
              (read_float(DY, p.offset_dy + i) - read_float(Totals, c) / count -
               xhat * (read_float(Totals, p.channels + c) / count));
    uint o = p.offset_dx + i;
    dx[o] = ACCUMULATE ? dx[o] + g : g;
  }
}
