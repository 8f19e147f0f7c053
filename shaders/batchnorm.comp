#version 450
// BatchNorm over x of N x C x S (S = T for BatchNorm1d, H*W for BatchNorm2d), PyTorch
// semantics. One workgroup per channel. TRAINING: batch mean and biased variance over
// N*S (two passes, for accuracy), running stats updated with the unbiased variance unless
// not UPDATE_RUNNING (generation on the speech's own statistics), mean and
// 1/sqrt(var + eps) saved for the backward pass. Otherwise: the running stats
// normalise, and nothing is written but y (the saved binding is unused). When the spatial
// size and both offsets are multiples of four, a channel's values are read and written four
// at a time (quads.glsl; four consecutive values then share a batch item).
#extension GL_GOOGLE_include_directive : require
#include "workgroup_sum.glsl"

layout(local_size_x = WORKGROUP_SUM_WIDTH) in;
layout(constant_id = 0) const bool TRAINING = true;
layout(constant_id = 1) const bool UPDATE_RUNNING = true;
layout(binding = 0) uniform samplerBuffer X4;
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(binding = 1) writeonly buffer Y4 { vec4 y4[]; };
layout(binding = 2) uniform samplerBuffer Gamma;
layout(binding = 3) uniform samplerBuffer Beta;
layout(binding = 4) buffer RunningMean { float running_mean[]; };
layout(binding = 5) buffer RunningVar { float running_var[]; };
layout(binding = 6) writeonly buffer Saved { float saved[]; };  // mean[C] then invstd[C]
#include "batchnorm_push.h"
#include "batchnorm_layout.glsl"
#include "quads.glsl"

void main() {
  uint c = gl_WorkGroupID.x;
  uint l = gl_LocalInvocationID.x;
  uint count = p.batch * p.spatial;
  uint quads = quads_of(count, p.offset_x | p.offset_y | p.spatial);
  const uint W = WORKGROUP_SUM_WIDTH;
  float mean, invstd;
  if (TRAINING) {
    float s = 0.0;
    for (uint q = l; q < quads; q += W) {
      vec4 v = texelFetch(X4, int((p.offset_x + channel_element(c, 4 * q)) / 4));
      s += (v.x + v.y) + (v.z + v.w);
    }
    for (uint m = 4 * quads + l; m < count; m += W)
      s += read_quad_float(X4, p.offset_x + channel_element(c, m));
    mean = workgroup_sum(s) / float(count);
    float sq = 0.0;
    for (uint q = l; q < quads; q += W) {
      vec4 d = texelFetch(X4, int((p.offset_x + channel_element(c, 4 * q)) / 4)) - mean;
      sq += dot(d, d);
    }
    for (uint m = 4 * quads + l; m < count; m += W) {
      float d = read_quad_float(X4, p.offset_x + channel_element(c, m)) - mean;
      sq += d * d;
    }
    float var = workgroup_sum(sq) / float(count);
    invstd = 1.0 / sqrt(var + p.eps);
    if (l == 0) {
      if (UPDATE_RUNNING) {
        float unbiased = var * (float(count) / float(count - 1));
        uint im = p.offset_mean + c, iv = p.offset_var + c;
        running_mean[im] = (1.0 - p.momentum) * running_mean[im] + p.momentum * mean;
        running_var[iv] = (1.0 - p.momentum) * running_var[iv] + p.momentum * unbiased;
      }
      saved[p.offset_saved + c] = mean;
      saved[p.offset_saved + p.channels + c] = invstd;
    }
  } else {
    mean = running_mean[p.offset_mean + c];
    invstd = 1.0 / sqrt(running_var[p.offset_var + c] + p.eps);
  }
  float scale = read_float(Gamma, p.offset_gamma + c) * invstd;
  float shift = read_float(Beta, p.offset_beta + c);
  for (uint q = l; q < quads; q += W) {
    uint i = channel_element(c, 4 * q);
    y4[(p.offset_y + i) / 4] = (texelFetch(X4, int((p.offset_x + i) / 4)) - mean) * scale + shift;
  }
  for (uint m = 4 * quads + l; m < count; m += W) {
    uint i = channel_element(c, m);
    y[p.offset_y + i] = (read_quad_float(X4, p.offset_x + i) - mean) * scale + shift;
  }
}
