#version 450
#extension GL_GOOGLE_include_directive : require
// The second half of a transposed convolution done as a GEMM (nn/ops/conv.cpp, for inputs
// narrower than the kernel): the GEMM has formed every product of the input and the weight,
//   cols[n][iy][ix][o][kh][kw] = sum_c x[n][c][iy][ix] * w[c][o][kh][kw],
// and this sums the taps that land on each output:
//   y[n][o][oy][ox] (+)= bias[o] + sum of cols[n][iy][ix][o][kh][kw]
//   over oy = iy * SH - pad_top + kh, ox = ix * SW - PAD_LEFT + kw.
// One invocation per output row (n, o, oy); the x axis is all constants (such inputs are a
// few positions wide), so its loops unroll, and with KW % 4 == 0 a 4-float fetch brings the
// taps of one kernel row. Taps are summed in a fixed order: deterministic, no atomics.
layout(local_size_x = 64) in;

layout(constant_id = 0) const uint KH = 1;
layout(constant_id = 1) const uint KW = 1;
layout(constant_id = 2) const uint SH = 1;
layout(constant_id = 3) const uint SW = 1;
layout(constant_id = 4) const uint IW = 1;  // the input's width
layout(constant_id = 5) const uint OW = 1;  // the output's width
layout(constant_id = 6) const uint PAD_LEFT = 0;
layout(constant_id = 7) const bool VEC = false;  // KW % 4 == 0: Cols is an RGBA32F view
layout(constant_id = 8) const bool BIAS = false;
layout(constant_id = 9) const bool ACCUMULATE = false;

layout(binding = 0) uniform samplerBuffer Cols;
layout(binding = 1) uniform samplerBuffer Bias;
layout(binding = 2) buffer Out { float Y[]; };

#include "col2im_push.h"

const uint KK = KH * KW;

float sum[OW];

void add_tap(uint ix, uint kw, float v) {
  int ox = int(ix * SW + kw) - int(PAD_LEFT);
  if (ox >= 0 && ox < int(OW)) sum[ox] += v;
}

void main() {
  uint o = gl_GlobalInvocationID.x, oy = gl_GlobalInvocationID.y, n = gl_GlobalInvocationID.z;
  if (o >= p.O) return;
  for (uint ox = 0; ox < OW; ++ox) sum[ox] = 0.0;
  for (uint kh = 0; kh < KH; ++kh) {
    int t = int(oy + p.pad_top) - int(kh);
    if (t < 0 || uint(t) % SH != 0 || uint(t) / SH >= p.H) continue;
    uint iy = uint(t) / SH;
    for (uint ix = 0; ix < IW; ++ix) {
      uint at = (((n * p.H + iy) * IW + ix) * p.O + o) * KK + kh * KW;
      if (VEC) {
        for (uint q = 0; q < KW / 4; ++q) {
          vec4 v = texelFetch(Cols, int(at / 4 + q));
          for (uint e = 0; e < 4; ++e) add_tap(ix, 4 * q + e, v[e]);
        }
      } else {
        for (uint kw = 0; kw < KW; ++kw) add_tap(ix, kw, texelFetch(Cols, int(at + kw)).x);
      }
    }
  }
  float bias = BIAS ? texelFetch(Bias, int(p.offset_b + o)).x : 0.0;
  uint row = p.offset_y + ((n * p.O + o) * p.OH + oy) * OW;
  for (uint ox = 0; ox < OW; ++ox) {
    float value = sum[ox] + bias;
    Y[row + ox] = ACCUMULATE ? Y[row + ox] + value : value;
  }
}
