#version 450
#extension GL_GOOGLE_include_directive : require
// Weight gradient of a convolution (Conv2d, Conv1d, Linear, and ConvTranspose with the
// roles of x and dy swapped) as an implicit GEMM on the register tile:
//   dw[o][c][kh][kw] += sum_{n,oh,ow} dy[n][o][oh][ow] * x[n][c][ih][iw]
// with ih, iw as in conv.comp (x outside the input is zero). Rows are output channels,
// columns (c, kh, kw), and k runs over (n, oh, ow): the reduction over the batch and time
// happens inside one invocation in a fixed order, so the result is deterministic.
// It always accumulates: gradients live in one buffer zeroed once per step.
// SPLIT (few outputs, long reductions such as audio.c1's 32 x 16 over 13 312 terms): the
// workgroups along z each take `k_chunk` consecutive k and store their block's sums in
// slice z of a scratch buffer bound as DW; reduce_partials.comp adds the slices in order.

#include "gemm_tile.glsl"
#include "fastdiv.glsl"

layout(constant_id = 6) const uint KH = 1;
layout(constant_id = 7) const uint KW = 1;
layout(constant_id = 8) const bool VEC_DY = false;  // 4-float fetches of dy along (oh, ow)
layout(constant_id = 9) const bool SPLIT = false;

layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) uniform samplerBuffer DY;  // RGBA32F view when VEC_DY, else R32F
layout(binding = 2) buffer Grad { float DW[]; };

#include "conv_weight_grad_push.h"

const uint KK = KH * KW;

uint row_dy[TM];  // dy[0][o][0][0] of each output channel
int col_kh[TN];   // kernel tap of each column
int col_kw[TN];
int col_off[TN];  // element offset of x[0][c][kh][kw] of each column

// Where depth k = (n, oh, ow) starts in dy (relative to a row) and in x.
struct Depth {
  uint dy;
  int x, h, w;
};

Depth depth(uint k) {
  uint P = p.OH * p.OW;
  uint n = fast_div(k, p.mul_p, p.shifts_p), q = k - n * P;
  uint oh = fast_div(q, p.mul_ow, p.shifts_ow), ow = q - oh * p.OW;
  Depth d;
  d.dy = n * p.O * P + q;
  d.h = int(oh * p.stride_h) - p.pad_top;
  d.w = int(ow * p.stride_w) - p.pad_left;
  d.x = int(p.offset_x + n * p.C * p.H * p.W) + d.h * int(p.W) + d.w;
  return d;
}

float load_x(Depth d, uint j) {
  bool inside = uint(d.h + col_kh[j]) < p.H && uint(d.w + col_kw[j]) < p.W;
  int at = d.x + col_off[j];
  float v = texelFetch(X, inside ? at : int(p.offset_x)).x;  // a padded tap reads x[0]
  return inside ? v : 0.0;
}

void tile_load(uint k0) {
  if (VEC_DY) {  // OH * OW % 4 == 0: each aligned group of 4 k lies in one sample
    for (uint q = 0; q < KU / 4; ++q) {
      uint at = depth(k0 + 4 * q).dy;
      for (uint i = 0; i < TM; ++i) {
        vec4 v = texelFetch(DY, int((row_dy[i] + at) >> 2));
        tile_a[i][4 * q] = v.x; tile_a[i][4 * q + 1] = v.y;
        tile_a[i][4 * q + 2] = v.z; tile_a[i][4 * q + 3] = v.w;
      }
    }
  }
  for (uint kk = 0; kk < KU; ++kk) {
    Depth d = depth(k0 + kk);
    if (!VEC_DY)
      for (uint i = 0; i < TM; ++i) tile_a[i][kk] = texelFetch(DY, int(row_dy[i] + d.dy)).x;
    for (uint j = 0; j < TN; ++j) tile_b[kk][j / 4][j % 4] = load_x(d, j);
  }
}

void tile_load_one(uint k) {
  Depth d = depth(k);
  for (uint i = 0; i < TM; ++i) {
    uint at = row_dy[i] + d.dy;
    tile_a[i][0] = VEC_DY ? texelFetch(DY, int(at >> 2))[at & 3u] : texelFetch(DY, int(at)).x;
  }
  for (uint j = 0; j < TN; ++j) tile_b[0][j / 4][j % 4] = load_x(d, j);
}

void main() {
  uint m0 = tile_m0(), n0 = tile_n0();
  uint columns = p.C * KK;
  if (m0 >= p.O || n0 >= columns) return;
  uint P = p.OH * p.OW;
  for (uint i = 0; i < TM; ++i) row_dy[i] = p.offset_dy + min(m0 + i, p.O - 1) * P;
  for (uint j = 0; j < TN; ++j) {
    uint column = min(n0 + j, columns - 1);
    uint c = column / KK, r = column % KK;
    col_kh[j] = int(r / KW);
    col_kw[j] = int(r % KW);
    col_off[j] = int(c * p.H * p.W) + col_kh[j] * int(p.W) + col_kw[j];
  }

  uint k_begin = gl_WorkGroupID.z * p.k_chunk;
  tile_multiply_range(k_begin, min(p.N * P, k_begin + p.k_chunk));

  uint slice = SPLIT ? gl_WorkGroupID.z * p.O * columns : p.offset_dw;
  for (uint i = 0; i < TM; ++i) {
    uint o = m0 + i;
    if (o >= p.O) break;
    for (uint j = 0; j < TN; ++j) {
      uint column = n0 + j;
      if (column >= columns) break;
      uint at = slice + o * columns + column;
      if (SPLIT)
        DW[at] = tile_acc[i][j / 4][j % 4];
      else
        DW[at] += tile_acc[i][j / 4][j % 4];
    }
  }
}
