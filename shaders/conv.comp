#version 450
#extension GL_GOOGLE_include_directive : require
// Convolution (PyTorch Conv2d; Conv1d and Linear are its H = 1 and 1 x 1 cases) as an
// implicit GEMM on the register tile, with no im2col buffer:
//   y[n][o][oh][ow] (+)= bias[o] + sum_{c,kh,kw} w[o][c][kh][kw] * x[n][c][ih][iw],
//   ih = oh * stride_h - pad_top + kh,  iw = ow * stride_w - pad_left + kw,
// where x outside the input reads as zero (zero padding, any amount per side: the host
// sizes the output). GEMM rows are output channels (A = the weight, O x C*KH*KW row-major),
// columns are (n, oh, ow) with the batch folded in so that short outputs still fill tiles,
// and k runs over (c, kh, kw). Also the backward-data pass of ConvTranspose (weight I x O x k
// read as O x I x k).

#include "gemm_tile.glsl"
#include "texel_reads.glsl"

layout(constant_id = 6) const uint KH = 1;
layout(constant_id = 7) const uint KW = 1;
layout(constant_id = 8) const bool VEC_W = false;  // 4-float fetches of weight rows
layout(constant_id = 9) const bool BIAS = false;
layout(constant_id = 10) const bool ACCUMULATE = false;
// KH * KW <= 32: which taps fall inside the input is one bit each per column, set up once,
// a shift and a test per element instead of two range checks.
layout(constant_id = 11) const bool TAP_MASK = false;
// The inference epilogue (conv_epilogue.glsl).
layout(constant_id = 12) const bool ACTIVATE = false;
layout(constant_id = 13) const float SLOPE = 0.0;
layout(constant_id = 14) const bool NORMALIZE = false;
// Rows (conv.cpp's row_window): the block's TN columns are consecutive outputs of one sample,
// so the KW taps of a channel read its stride * (TN - 1) + KW consecutive floats. They are
// fetched once per channel as 4-float texels (X is an RGBA32F view) rather than once per tap
// and column; WINDOW_SHIFT is where that window starts in its first texel, WINDOW_STRIDE the
// rows' stride. KU is a multiple of KW.
layout(constant_id = 15) const bool ROW_WINDOW = false;
layout(constant_id = 16) const uint WINDOW_SHIFT = 0;
layout(constant_id = 17) const uint WINDOW_STRIDE = 1;

layout(binding = 0) uniform samplerBuffer X;  // RGBA32F view when ROW_WINDOW, else R32F
layout(binding = 1) uniform samplerBuffer Wt;  // RGBA32F view when VEC_W, else R32F
layout(binding = 2) uniform samplerBuffer Bias;
layout(binding = 3) buffer Out { float Y[]; };

#include "conv_push.h"
#include "conv_epilogue.glsl"

const uint KK = KH * KW;

uint row_w[TM];     // weight row of each output channel
int col_h[TN];      // top-left input position of each output column
int col_w[TN];
int col_x[TN];      // element index of x[n][0][col_h][col_w] (may lie before the tensor)
uint col_taps[TN];  // bit kh * KW + kw: that tap lies inside the input (TAP_MASK)
uint col_out[TN];   // element index of y[n][0][oh][ow]

// ROW_WINDOW: the floats of one channel's window and the texels that hold them; the window's
// input 0 is at position ow0 * stride - pad_left of its row.
const uint WINDOW = WINDOW_STRIDE * (TN - 1) + KW;
const uint WINDOW_TEXELS = (WINDOW_SHIFT + WINDOW + 3) / 4;
const uint WINDOW_CHANNELS = KU >= KW ? KU / KW : 1;
#include "row_windows.glsl"

bool tap_inside(uint j, uint kh, uint kw) {
  return uint(col_h[j] + int(kh)) < p.H && uint(col_w[j] + int(kw)) < p.W;
}

// x for depth k and column j of this block; the depth split is by constants (cheap).
float load_x(uint k, uint j) {
  uint c = k / KK, r = k % KK;
  uint kh = r / KW, kw = r % KW;
  bool inside = TAP_MASK ? ((col_taps[j] >> r) & 1u) != 0 : tap_inside(j, kh, kw);
  int at = inside ? col_x[j] + int(c * p.H * p.W + kh * p.W + kw) : int(p.offset_x);
  float v = ROW_WINDOW ? read_quad_float(X, uint(at)) : read_float(X, uint(at));
  return inside ? v : 0.0;  // a padded tap read x[0]
}

// B for the KU / KW channels from k0 (ROW_WINDOW: WINDOW_CHANNELS is KU / KW).
void load_row_windows(uint k0) {
  fetch_row_windows(k0 / KW);
  mask_row_windows(WINDOW_SHIFT);
  for (uint kk = 0; kk < KU; ++kk)
    for (uint j = 0; j < TN; ++j)
      tile_b[kk][j / 4][j % 4] = window[kk / KW][WINDOW_SHIFT + WINDOW_STRIDE * j + kk % KW];
}

void tile_load(uint k0) {
  for (uint i = 0; i < TM; ++i) {
    uint at = row_w[i] + k0;
    if (VEC_W) {
      for (uint q = 0; q < KU / 4; ++q) {
        vec4 v = texelFetch(Wt, int((at >> 2) + q));
        tile_a[i][4 * q] = v.x; tile_a[i][4 * q + 1] = v.y;
        tile_a[i][4 * q + 2] = v.z; tile_a[i][4 * q + 3] = v.w;
      }
    } else {
      for (uint kk = 0; kk < KU; ++kk) tile_a[i][kk] = texelFetch(Wt, int(at + kk)).x;
    }
  }
  if (ROW_WINDOW) {
    load_row_windows(k0);
  } else {
    for (uint kk = 0; kk < KU; ++kk)
      for (uint j = 0; j < TN; ++j) tile_b[kk][j / 4][j % 4] = load_x(k0 + kk, j);
  }
}

void tile_load_one(uint k) {
  for (uint i = 0; i < TM; ++i) {
    uint at = row_w[i] + k;
    tile_a[i][0] = VEC_W ? texelFetch(Wt, int(at >> 2))[at & 3u] : texelFetch(Wt, int(at)).x;
  }
  for (uint j = 0; j < TN; ++j) tile_b[0][j / 4][j % 4] = load_x(k, j);
}

void main() {
  uint m0 = tile_m0(), n0 = tile_n0();
  uint P = p.OH * p.OW, columns = p.N * P;
  if (m0 >= p.O || n0 >= columns) return;
  uint K = p.C * KK;
  for (uint i = 0; i < TM; ++i) row_w[i] = p.offset_w + min(m0 + i, p.O - 1) * K;
  for (uint j = 0; j < TN; ++j) {
    uint column = min(n0 + j, columns - 1);
    uint n = column / P, q = column % P;
    col_h[j] = int((q / p.OW) * p.stride_h) - p.pad_top;
    col_w[j] = int((q % p.OW) * p.stride_w) - p.pad_left;
    col_x[j] = int(p.offset_x + n * p.C * p.H * p.W) + col_h[j] * int(p.W) + col_w[j];
    col_out[j] = p.offset_y + n * p.O * P + q;
    col_taps[j] = 0;
    if (TAP_MASK)
      for (uint r = 0; r < KK; ++r)
        if (tap_inside(j, r / KW, r % KW)) col_taps[j] |= 1u << r;
  }
  if (ROW_WINDOW) set_up_row_windows(col_x[0], WINDOW_SHIFT, col_w[0]);

  tile_multiply(K);

  // Each column's output position comes from the set-up above rather than from divisions per
  // stored element (256 of them, unrolled, in a 16 x 16 tile's code).
  uint stored_columns = min(TN, columns - n0);
  for (uint i = 0; i < TM; ++i) {
    uint o = m0 + i;
    if (o >= p.O) break;
    float bias = BIAS ? texelFetch(Bias, int(p.offset_b + o)).x : 0.0;
    Normalization norm = normalization_of(o);
    for (uint j = 0; j < TN; ++j) {
      if (j >= stored_columns) break;
      uint at = col_out[j] + o * P;
      float value = epilogue(norm, tile_acc[i][j / 4][j % 4] + bias);
      Y[at] = ACCUMULATE ? Y[at] + value : value;
    }
  }
}
