#version 450
#extension GL_GOOGLE_include_directive : require
// The second step of split BatchNorm statistics: one invocation per channel combines the
// stretches of batchnorm_stats.comp in ascending order (Chan et al.'s pairwise update, exact
// in exact arithmetic), n_s being each stretch's length:
//   mean = sum_s n_s mean_s / M,  M2 = sum_s (M2_s + n_s (mean_s - mean)^2),  var = M2 / M,
// then saves mean and 1/sqrt(var + eps) and, when UPDATE_RUNNING, updates the running
// statistics with the unbiased variance, as batchnorm.comp does unsplit.
#include "batchnorm_split_push.h"
#include "texel_reads.glsl"

layout(local_size_x = 64) in;
layout(constant_id = 0) const bool UPDATE_RUNNING = true;
layout(binding = 0) uniform samplerBuffer Partials;
layout(binding = 1) buffer RunningMean { float running_mean[]; };
layout(binding = 2) buffer RunningVar { float running_var[]; };
layout(binding = 3) writeonly buffer Saved { float saved[]; };  // mean[C] then invstd[C]

void main() {
  uint c = gl_GlobalInvocationID.x;
  if (c >= p.channels) return;
  uint count = p.batch * p.spatial;
  float total = 0.0;
  for (uint s = 0; s < p.splits; ++s) {
    float n = float(min(p.chunk, count - s * p.chunk));
    total += n * read_float(Partials, s * p.channels + c);
  }
  float mean = total / float(count);
  float m2 = 0.0;
  for (uint s = 0; s < p.splits; ++s) {
    float n = float(min(p.chunk, count - s * p.chunk));
    float d = read_float(Partials, s * p.channels + c) - mean;
    m2 += read_float(Partials, (p.splits + s) * p.channels + c) + n * d * d;
  }
  float var = m2 / float(count);
  if (UPDATE_RUNNING) {
    float unbiased = var * (float(count) / float(count - 1));
    uint im = p.offset_mean + c, iv = p.offset_var + c;
    running_mean[im] = (1.0 - p.momentum) * running_mean[im] + p.momentum * mean;
    running_var[iv] = (1.0 - p.momentum) * running_var[iv] + p.momentum * unbiased;
  }
  saved[p.offset_saved + c] = mean;
  saved[p.offset_saved + p.channels + c] = 1.0 / sqrt(var + p.eps);
}
