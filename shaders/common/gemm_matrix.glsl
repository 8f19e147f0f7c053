// The explicit-matrix GEMM on the shared tile (gemm_tile.glsl), included by gemm.comp
// (operands through texel buffers) and gemm_ssbo.comp (storage-buffer fallback).
// C = alpha * op(A) * op(B) + beta * C, batched over gl_WorkGroupID.z.
//
// The including file defines:
//   float fetch_a(uint index), fetch_b(uint index)       one element
//   vec4  fetch_a4(uint index4), fetch_b4(uint index4)   elements 4*index4 .. 4*index4+3
// and VEC_A / VEC_B say whether fetch_x4 may be used along the operand's contiguous axis
// (the host guarantees 4-aligned offsets, strides and a contiguous extent divisible by 4).

#include "gemm_tile.glsl"

layout(constant_id = 6) const bool TRANS_A = false;
layout(constant_id = 7) const bool TRANS_B = false;
layout(constant_id = 8) const bool VEC_A = false;
layout(constant_id = 9) const bool VEC_B = false;

#include "gemm_push.h"

layout(binding = 2) buffer OutC { float C[]; };

// This invocation's rows and columns, clamped onto valid data at the edges, and the vector
// starts along a contiguous M or N axis (that extent is a multiple of 4 then).
uint row[TM];
uint col[TN];
uint row4[TM / 4];
uint col4[TN4];
uint base_a, base_b;

void tile_load(uint k0) {
  if (!TRANS_A) {  // A is M x K, contiguous along k
    for (uint i = 0; i < TM; ++i) {
      uint at = base_a + row[i] * p.lda + k0;
      if (VEC_A) {
        for (uint q = 0; q < KU / 4; ++q) {
          vec4 v = fetch_a4((at >> 2) + q);
          tile_a[i][4 * q] = v.x; tile_a[i][4 * q + 1] = v.y;
          tile_a[i][4 * q + 2] = v.z; tile_a[i][4 * q + 3] = v.w;
        }
      } else {
        for (uint kk = 0; kk < KU; ++kk) tile_a[i][kk] = fetch_a(at + kk);
      }
    }
  } else {  // A is stored K x M, contiguous along m
    for (uint kk = 0; kk < KU; ++kk) {
      uint at = base_a + (k0 + kk) * p.lda;
      if (VEC_A) {
        for (uint q = 0; q < TM / 4; ++q) {
          vec4 v = fetch_a4((at + row4[q]) >> 2);
          tile_a[4 * q][kk] = v.x; tile_a[4 * q + 1][kk] = v.y;
          tile_a[4 * q + 2][kk] = v.z; tile_a[4 * q + 3][kk] = v.w;
        }
      } else {
        for (uint i = 0; i < TM; ++i) tile_a[i][kk] = fetch_a(at + row[i]);
      }
    }
  }
  if (!TRANS_B) {  // B is K x N, contiguous along n
    for (uint kk = 0; kk < KU; ++kk) {
      uint at = base_b + (k0 + kk) * p.ldb;
      for (uint q = 0; q < TN4; ++q) {
        if (VEC_B) {
          tile_b[kk][q] = fetch_b4((at + col4[q]) >> 2);
        } else {
          tile_b[kk][q] = vec4(fetch_b(at + col[4 * q]), fetch_b(at + col[4 * q + 1]),
                               fetch_b(at + col[4 * q + 2]), fetch_b(at + col[4 * q + 3]));
        }
      }
    }
  } else {  // B is stored N x K, contiguous along k
    for (uint j = 0; j < TN; ++j) {
      uint at = base_b + col[j] * p.ldb + k0;
      for (uint q = 0; q < KU / 4; ++q) {
        vec4 v = VEC_B ? fetch_b4((at >> 2) + q)
                       : vec4(fetch_b(at + 4 * q), fetch_b(at + 4 * q + 1),
                              fetch_b(at + 4 * q + 2), fetch_b(at + 4 * q + 3));
        tile_b[4 * q][j / 4][j % 4] = v.x;
        tile_b[4 * q + 1][j / 4][j % 4] = v.y;
        tile_b[4 * q + 2][j / 4][j % 4] = v.z;
        tile_b[4 * q + 3][j / 4][j % 4] = v.w;
      }
    }
  }
}

void tile_load_one(uint k) {
  for (uint i = 0; i < TM; ++i)
    tile_a[i][0] = fetch_a(base_a + (TRANS_A ? k * p.lda + row[i] : row[i] * p.lda + k));
  for (uint q = 0; q < TN4; ++q)
    for (uint c = 0; c < 4; ++c) {
      uint n = col[4 * q + c];
      tile_b[0][q][c] = fetch_b(base_b + (TRANS_B ? n * p.ldb + k : k * p.ldb + n));
    }
}

void main() {
  uint m0 = tile_m0(), n0 = tile_n0();
  if (m0 >= p.M || n0 >= p.N) return;
  uint batch = gl_WorkGroupID.z;
  base_a = p.offset_a + batch * p.stride_a;
  base_b = p.offset_b + batch * p.stride_b;
  for (uint i = 0; i < TM; ++i) row[i] = min(m0 + i, p.M - 1);
  for (uint j = 0; j < TN; ++j) col[j] = min(n0 + j, p.N - 1);
  for (uint q = 0; q < TM / 4; ++q) row4[q] = min(m0 + 4 * q, p.M - 4);
  for (uint q = 0; q < TN4; ++q) col4[q] = min(n0 + 4 * q, p.N - 4);

  tile_multiply(p.K);

  uint base_c = p.offset_c + batch * p.stride_c;
  for (uint i = 0; i < TM; ++i) {
    uint m = m0 + i;
    if (m >= p.M) break;
    for (uint j = 0; j < TN; ++j) {
      uint n = n0 + j;
      if (n >= p.N) break;
      uint at = base_c + m * p.ldc + n;
      float value = p.alpha * tile_acc[i][j / 4][j % 4];
      // beta == 0 never reads C, so stale NaNs in the output cannot leak in.
      C[at] = p.beta == 0.0 ? value : value + p.beta * C[at];
    }
  }
}
