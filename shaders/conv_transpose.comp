#version 450
#extension GL_GOOGLE_include_directive : require
// Transposed convolution (PyTorch ConvTranspose2d/1d) as an implicit GEMM on the register
// tile; it is also the backward-data pass of every convolution (Conv2d, Conv1d, Linear):
//   y[n][o][oy][ox] (+)= bias[o] + sum of x[n][c][iy][ix] * w[c][o][kh][kw]
//   over oy = iy * SH - pad_top + kh, ox = ix * SW - pad_left + kw,
// x N x C x H x W, w C x O x KH x KW; the host gives the output size. An output row oy only
// meets the taps kh congruent to oy + pad_top modulo SH, so the outputs are split into
// SH * SW phases (ry, rx) = ((oy + pad_top) mod SH, (ox + pad_left) mod SW), one per
// gl_WorkGroupID.z. Within a phase the mapping is a dense GEMM: rows o, columns (n, oy, ox),
// k = (c, a, b) with kh = ry + SH * a, kw = rx + SW * b, iy = qy - a, ix = qx - b and
// qy = (oy + pad_top) / SH: no multiply is spent on taps that cannot reach the output.

#include "gemm_tile.glsl"
#include "texel_reads.glsl"

layout(constant_id = 6) const uint KH = 1;
layout(constant_id = 7) const uint KW = 1;
layout(constant_id = 8) const uint SH = 1;
layout(constant_id = 9) const uint SW = 1;
layout(constant_id = 10) const bool BIAS = false;
layout(constant_id = 11) const bool ACCUMULATE = false;
// KH * KW == 4 with 4-aligned weights and AA dividing KU (ConvTranspose1d and Conv1d
// backward-data with kernel 4): one 4-float fetch brings all taps of a (c, o) pair.
layout(constant_id = 12) const bool VEC_TAPS = false;
// The strides divide the kernel: every phase has exactly AH x AW real taps.
layout(constant_id = 13) const bool ALL_TAPS = false;
// AH * AW <= 32: which taps read inside the input is one bit each per column (as in
// conv.comp).
layout(constant_id = 14) const bool TAP_MASK = false;
// One phase (unit strides), O % 4 == 0, 4-aligned weights and KU a multiple of KH * KW:
// the taps of four consecutive output channels for one input channel, w[c][o .. o+3][..],
// are 4 * KH * KW consecutive floats, so KH * KW 4-float fetches bring them all.
layout(constant_id = 15) const bool VEC_ROWS = false;
// The inference epilogue (conv_epilogue.glsl).
layout(constant_id = 16) const bool ACTIVATE = false;
layout(constant_id = 17) const float SLOPE = 0.0;
layout(constant_id = 18) const bool NORMALIZE = false;
// Rows (conv.cpp's transpose_row_window; conv.comp's ROW_WINDOW): within a phase the block's
// TN columns are consecutive outputs of one sample whose taps read TN + AW - 1 consecutive
// inputs per channel, fetched once per channel as 4-float texels (X is an RGBA32F view). The
// window starts where the phase puts it within its first texel, so B is filled by one of four
// constant-shift copies. KU is a multiple of AA.
layout(constant_id = 19) const bool ROW_WINDOW = false;

layout(binding = 0) uniform samplerBuffer X;  // RGBA32F view when ROW_WINDOW, else R32F
layout(binding = 1) uniform samplerBuffer Wt;  // RGBA32F view when VEC_TAPS or VEC_ROWS
layout(binding = 2) uniform samplerBuffer Bias;
layout(binding = 3) buffer Out { float Y[]; };

#include "conv_transpose_push.h"
#include "conv_epilogue.glsl"

const uint AH = (KH + SH - 1) / SH;  // taps per phase along each axis
const uint AW = (KW + SW - 1) / SW;
const uint AA = AH * AW;

uint ry, rx;          // this workgroup's phase
uint row_w[TM];       // w[0][o][0][0] of each output channel
uint row4_w[TM / 4];  // the same for each group of 4 rows, kept inside the weight (VEC_ROWS)
int col_y[TN];        // qy, qx of each output column
int col_x[TN];
int col_at[TN];       // element index of x[n][0][qy][qx] (may lie outside the tensor)
uint col_taps[TN];    // bit a * AW + b: x[qy - a][qx - b] lies inside the input (TAP_MASK)
uint col_out[TN];     // element index of y[n][0][oy][ox]

// ROW_WINDOW: the floats of one channel's window (starting AW - 1 before column 0's qx) and
// the texels that hold them, whatever the window's shift.
const uint WINDOW = TN + AW - 1;
const uint WINDOW_TEXELS = (3 + WINDOW + 3) / 4;
const uint WINDOW_CHANNELS = KU >= AA ? KU / AA : 1;
uint window_shift;  // where in its first texel the window starts
#include "row_windows.glsl"

bool tap_inside(uint j, uint a, uint b) {
  return uint(col_y[j] - int(a)) < p.H && uint(col_x[j] - int(b)) < p.W;
}

float load_w(uint k, uint i) {
  uint c = k / AA, r = k % AA;
  uint kh = ry + SH * (r / AW), kw = rx + SW * (r % AW);
  bool inside = ALL_TAPS || (kh < KH && kw < KW);
  uint at = inside ? row_w[i] + c * p.O * KH * KW + kh * KW + kw : p.offset_w;  // or w[0]
  float v = VEC_TAPS || VEC_ROWS ? texelFetch(Wt, int(at >> 2))[at & 3u] : texelFetch(Wt, int(at)).x;
  return inside ? v : 0.0;
}

float load_x(uint k, uint j) {
  uint c = k / AA, r = k % AA;
  uint a = r / AW, b = r % AW;
  bool inside = TAP_MASK ? ((col_taps[j] >> r) & 1u) != 0 : tap_inside(j, a, b);
  int at = inside ? col_at[j] + int(c * p.H * p.W) - int(a * p.W + b) : int(p.offset_x);
  float v = ROW_WINDOW ? read_quad_float(X, uint(at)) : read_float(X, uint(at));
  return inside ? v : 0.0;  // a padded tap read x[0]
}

// B from the fetched windows, for one shift (a constant at each call, so the indices are).
// Tap b of column j reads the window's input AW - 1 - b + j.
void fill_b_from_windows(uint shift) {
  mask_row_windows(shift);
  for (uint kk = 0; kk < KU; ++kk)
    for (uint j = 0; j < TN; ++j)
      tile_b[kk][j / 4][j % 4] = window[kk / AA][shift + AW - 1 - kk % AA + j];
}

// B for the KU / AA channels from k0 (ROW_WINDOW: WINDOW_CHANNELS is KU / AA).
void load_row_windows(uint k0) {
  fetch_row_windows(k0 / AA);
  if (window_shift == 0) fill_b_from_windows(0);
  else if (window_shift == 1) fill_b_from_windows(1);
  else if (window_shift == 2) fill_b_from_windows(2);
  else fill_b_from_windows(3);
}

void tile_load(uint k0) {
  if (VEC_TAPS) {
    for (uint i = 0; i < TM; ++i)
      for (uint cc = 0; cc < KU / AA; ++cc) {
        uint c = k0 / AA + cc;
        vec4 taps = texelFetch(Wt, int((row_w[i] + c * p.O * 4) >> 2));
        for (uint r = 0; r < AA; ++r) {
          uint kh = ry + SH * (r / AW), kw = rx + SW * (r % AW);
          tile_a[i][cc * AA + r] = ALL_TAPS || (kh < KH && kw < KW) ? taps[kh * KW + kw] : 0.0;
        }
      }
  } else if (VEC_ROWS) {
    for (uint g = 0; g < TM / 4; ++g)
      for (uint cc = 0; cc < KU / AA; ++cc) {
        uint at4 = (row4_w[g] + (k0 / AA + cc) * p.O * AA) >> 2;
        for (uint f = 0; f < AA; ++f) {
          vec4 v = texelFetch(Wt, int(at4 + f));
          for (uint e = 0; e < 4; ++e)  // float 4f + e is row (4f + e) / AA, tap (4f + e) % AA
            tile_a[4 * g + (4 * f + e) / AA][cc * AA + (4 * f + e) % AA] = v[e];
        }
      }
  } else {
    for (uint i = 0; i < TM; ++i)
      for (uint kk = 0; kk < KU; ++kk) tile_a[i][kk] = load_w(k0 + kk, i);
  }
  if (ROW_WINDOW) {
    load_row_windows(k0);
  } else {
    for (uint kk = 0; kk < KU; ++kk)
      for (uint j = 0; j < TN; ++j) tile_b[kk][j / 4][j % 4] = load_x(k0 + kk, j);
  }
}

void tile_load_one(uint k) {
  for (uint i = 0; i < TM; ++i) tile_a[i][0] = load_w(k, i);
  for (uint j = 0; j < TN; ++j) tile_b[0][j / 4][j % 4] = load_x(k, j);
}

void main() {
  ry = gl_WorkGroupID.z / SW;
  rx = gl_WorkGroupID.z % SW;
  // The first output row and column of this phase, and how many there are.
  uint oy0 = (ry + SH - p.pad_top % SH) % SH, ox0 = (rx + SW - p.pad_left % SW) % SW;
  uint UH = oy0 < p.OH ? (p.OH - oy0 + SH - 1) / SH : 0;
  uint UW = ox0 < p.OW ? (p.OW - ox0 + SW - 1) / SW : 0;
  uint U = UH * UW, columns = p.N * U;
  uint m0 = tile_m0(), n0 = tile_n0();
  if (m0 >= p.O || n0 >= columns) return;
  for (uint i = 0; i < TM; ++i) row_w[i] = p.offset_w + min(m0 + i, p.O - 1) * KH * KW;
  if (VEC_ROWS)
    for (uint g = 0; g < TM / 4; ++g) row4_w[g] = p.offset_w + min(m0 + 4 * g, p.O - 4) * AA;
  for (uint j = 0; j < TN; ++j) {
    uint column = min(n0 + j, columns - 1);
    uint n = column / U, u = column % U;
    uint oy = oy0 + SH * (u / UW), ox = ox0 + SW * (u % UW);
    col_y[j] = int((oy + p.pad_top) / SH);
    col_x[j] = int((ox + p.pad_left) / SW);
    col_out[j] = p.offset_y + ((n * p.O) * p.OH + oy) * p.OW + ox;
    col_at[j] = int(p.offset_x + n * p.C * p.H * p.W) + col_y[j] * int(p.W) + col_x[j];
    col_taps[j] = 0;
    if (TAP_MASK)
      for (uint r = 0; r < AA; ++r)
        if (tap_inside(j, r / AW, r % AW)) col_taps[j] |= 1u << r;
  }
  if (ROW_WINDOW) {  // one row (H = 1, qy = 0)
    int start = col_at[0] - int(AW - 1);
    window_shift = uint(start & 3);
    set_up_row_windows(start, window_shift, col_x[0] - int(AW - 1));
  }

  tile_multiply(p.C * AA);

  // Output positions from the set-up above rather than divisions per stored element (as in
  // conv.comp).
  uint stored_columns = min(TN, columns - n0);
  for (uint i = 0; i < TM; ++i) {
    uint o = m0 + i;
    if (o >= p.O) break;
    float bias = BIAS ? texelFetch(Bias, int(p.offset_b + o)).x : 0.0;
    Normalization norm = normalization_of(o);
    for (uint j = 0; j < TN; ++j) {
      if (j >= stored_columns) break;
      uint at = col_out[j] + o * p.OH * p.OW;
      float value = epilogue(norm, tile_acc[i][j / 4][j % 4] + bias);
      Y[at] = ACCUMULATE ? Y[at] + value : value;
    }
  }
}
