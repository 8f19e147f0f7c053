#version 450
#extension GL_GOOGLE_include_directive : require
// Transposed convolution (see conv_transpose.comp for the definition and the phases along
// y) for inputs narrower than the kernel along x, such as the backward-data pass of
// audio.c3 (dy is 2 wide, the kernel 4): there most of conv_transpose.comp's taps along x
// fall outside the input and multiply zeros. Here the output's x axis joins the rows and
// k runs over the input's x positions instead of the kernel's taps:
//   rows (o, ox), columns (n, oy) of one phase of y, k = (c, a, ix) with
//   kh = ry + SH * a, iy = qy - a and kw = ox + pad_left - ix * SW (zero outside the kernel),
// so the work is O * OW x N * OH x C * AH * W against C * AH * AW * O x N * OH * OW: the
// host picks this kernel when W < AW.

#include "gemm_tile.glsl"

layout(constant_id = 5) const uint KH = 1;
layout(constant_id = 6) const uint KW = 1;
layout(constant_id = 7) const uint SH = 1;
layout(constant_id = 8) const uint SW = 1;
layout(constant_id = 9) const uint IW = 1;  // the input's width
layout(constant_id = 10) const bool BIAS = false;
layout(constant_id = 11) const bool ACCUMULATE = false;

layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) uniform samplerBuffer Wt;
layout(binding = 2) uniform samplerBuffer Bias;
layout(binding = 3) buffer Out { float Y[]; };

layout(push_constant) uniform Shape {
  uint N, C, H;  // input (width IW)
  uint O, OH, OW;  // output
  uint pad_top, pad_left;
  uint offset_x, offset_w, offset_b, offset_y;  // elements
} p;

const uint AH = (KH + SH - 1) / SH;  // taps along y per phase
const uint DEPTH = AH * IW;          // k per input channel

uint ry;          // this workgroup's phase along y
uint row_w[TM];   // w[0][o][0][0] of each row
int row_kw[TM];   // ox + pad_left of each row
int col_y[TN];    // qy of each column
int col_at[TN];   // element index of x[n][0][qy][0] (may lie outside the tensor)

float load_w(uint k, uint i) {
  uint c = k / DEPTH, r = k % DEPTH;
  uint kh = ry + SH * (r / IW);
  int kw = row_kw[i] - int((r % IW) * SW);
  bool inside = kh < KH && uint(kw) < KW;
  int at = int(row_w[i] + c * p.O * KH * KW + kh * KW) + kw;
  float v = texelFetch(Wt, inside ? at : 0).x;
  return inside ? v : 0.0;
}

float load_x(uint k, uint j) {
  uint c = k / DEPTH, r = k % DEPTH;
  uint a = r / IW, ix = r % IW;
  bool inside = uint(col_y[j] - int(a)) < p.H;
  int at = col_at[j] + int(c * p.H * IW + ix) - int(a * IW);
  float v = texelFetch(X, inside ? at : 0).x;
  return inside ? v : 0.0;
}

void tile_load(uint k0) {
  for (uint i = 0; i < TM; ++i)
    for (uint kk = 0; kk < KU; ++kk) tile_a[i][kk] = load_w(k0 + kk, i);
  for (uint kk = 0; kk < KU; ++kk)
    for (uint j = 0; j < TN; ++j) tile_b[kk][j / 4][j % 4] = load_x(k0 + kk, j);
}

void tile_load_one(uint k) {
  for (uint i = 0; i < TM; ++i) tile_a[i][0] = load_w(k, i);
  for (uint j = 0; j < TN; ++j) tile_b[0][j / 4][j % 4] = load_x(k, j);
}

void main() {
  ry = gl_WorkGroupID.z;
  uint oy0 = (ry + SH - p.pad_top % SH) % SH;
  uint UH = oy0 < p.OH ? (p.OH - oy0 + SH - 1) / SH : 0;
  uint rows = p.O * p.OW, columns = p.N * UH;
  uint m0 = tile_m0(), n0 = tile_n0();
  if (m0 >= rows || n0 >= columns) return;
  for (uint i = 0; i < TM; ++i) {
    uint row = min(m0 + i, rows - 1);
    row_w[i] = p.offset_w + (row / p.OW) * KH * KW;
    row_kw[i] = int(row % p.OW + p.pad_left);
  }
  for (uint j = 0; j < TN; ++j) {
    uint column = min(n0 + j, columns - 1);
    uint n = column / UH, u = column % UH;
    col_y[j] = int((oy0 + SH * u + p.pad_top) / SH);
    col_at[j] = int(p.offset_x + n * p.C * p.H * IW) + col_y[j] * int(IW);
  }

  tile_multiply(p.C * DEPTH);

  for (uint i = 0; i < TM; ++i) {
    uint row = m0 + i;
    if (row >= rows) break;
    uint o = row / p.OW, ox = row % p.OW;
    float bias = BIAS ? texelFetch(Bias, int(p.offset_b + o)).x : 0.0;
    for (uint j = 0; j < TN; ++j) {
      uint column = n0 + j;
      if (column >= columns) break;
      uint n = column / UH, oy = oy0 + SH * (column % UH);
      uint at = p.offset_y + ((n * p.O + o) * p.OH + oy) * p.OW + ox;
      float value = tile_acc[i][j / 4][j % 4] + bias;
      Y[at] = ACCUMULATE ? Y[at] + value : value;
    }
  }
}
