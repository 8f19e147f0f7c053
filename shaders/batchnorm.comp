#version 450
// BatchNorm over x of N x C x S (S = T for BatchNorm1d, H*W for BatchNorm2d), PyTorch
// semantics. One workgroup per channel. TRAINING: batch mean and biased variance over
// N*S (two passes, for accuracy), running stats updated with the unbiased variance,
// mean and 1/sqrt(var + eps) saved for the backward pass. Otherwise: the running stats
// normalise, and nothing is written but y (the saved binding is unused).
#extension GL_GOOGLE_include_directive : require
#include "workgroup_sum.glsl"

layout(local_size_x = WORKGROUP_SUM_WIDTH) in;
layout(constant_id = 0) const bool TRAINING = true;
layout(binding = 0) readonly buffer X { float x[]; };
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(binding = 2) readonly buffer Gamma { float gamma[]; };
layout(binding = 3) readonly buffer Beta { float beta[]; };
layout(binding = 4) buffer RunningMean { float running_mean[]; };
layout(binding = 5) buffer RunningVar { float running_var[]; };
layout(binding = 6) writeonly buffer Saved { float saved[]; };  // mean[C] then invstd[C]
#include "batchnorm_push.h"
#include "batchnorm_layout.glsl"


void main() {
  uint c = gl_WorkGroupID.x;
  uint l = gl_LocalInvocationID.x;
  uint count = p.batch * p.spatial;
  float mean, invstd;
  if (TRAINING) {
    float s = 0.0;
    for (uint m = l; m < count; m += WORKGROUP_SUM_WIDTH) s += x[p.offset_x + channel_element(c, m)];
    mean = workgroup_sum(s) / float(count);
    float q = 0.0;
    for (uint m = l; m < count; m += WORKGROUP_SUM_WIDTH) {
      float d = x[p.offset_x + channel_element(c, m)] - mean;
      q += d * d;
    }
    float var = workgroup_sum(q) / float(count);
    invstd = 1.0 / sqrt(var + p.eps);
    if (l == 0) {
      float unbiased = var * (float(count) / float(count - 1));
      uint im = p.offset_mean + c, iv = p.offset_var + c;
      running_mean[im] = (1.0 - p.momentum) * running_mean[im] + p.momentum * mean;
      running_var[iv] = (1.0 - p.momentum) * running_var[iv] + p.momentum * unbiased;
      saved[p.offset_saved + c] = mean;
      saved[p.offset_saved + p.channels + c] = invstd;
    }
  } else {
    mean = running_mean[p.offset_mean + c];
    invstd = 1.0 / sqrt(running_var[p.offset_var + c] + p.eps);
  }
  float scale = gamma[p.offset_gamma + c] * invstd;
  float shift = beta[p.offset_beta + c];
  for (uint m = l; m < count; m += WORKGROUP_SUM_WIDTH) {
    uint i = channel_element(c, m);
    y[p.offset_y + i] = (x[p.offset_x + i] - mean) * scale + shift;
  }
}
