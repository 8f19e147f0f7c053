// Register-blocked GEMM body shared by gemm.comp (operands through texel buffers) and
// gemm_ssbo.comp (storage-buffer fallback). C = alpha * op(A) * op(B) + beta * C, batched
// over gl_WorkGroupID.z. Each invocation owns a TM x TN block of C and keeps it in vec4
// registers; KU values of k are loaded per iteration and each accumulator receives all
// its KU updates back to back (faster on CPU drivers than interleaving).
//
// The including file defines:
//   float fetch_a(uint index), fetch_b(uint index)       one element
//   vec4  fetch_a4(uint index4), fetch_b4(uint index4)   elements 4*index4 .. 4*index4+3
// and VEC_A / VEC_B say whether fetch_x4 may be used along the operand's contiguous axis
// (the host guarantees 4-aligned offsets, strides and a contiguous extent divisible by 4).

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint TM = 16;  // rows of C per invocation, multiple of 4
layout(constant_id = 3) const uint TN = 16;  // columns of C per invocation, multiple of 4
layout(constant_id = 4) const uint KU = 8;   // k per main-loop iteration, multiple of 4
layout(constant_id = 5) const bool TRANS_A = false;
layout(constant_id = 6) const bool TRANS_B = false;
layout(constant_id = 7) const bool VEC_A = false;
layout(constant_id = 8) const bool VEC_B = false;

layout(push_constant) uniform Shape {
  uint M, N, K;
  uint lda, ldb, ldc;
  uint offset_a, offset_b, offset_c;  // elements
  uint stride_a, stride_b, stride_c;  // elements between batch entries
  float alpha, beta;
} p;

layout(binding = 2) buffer OutC { float C[]; };

const uint TN4 = TN / 4;

void main() {
  uint n0 = gl_GlobalInvocationID.x * TN;
  uint m0 = gl_GlobalInvocationID.y * TM;
  if (m0 >= p.M || n0 >= p.N) return;
  uint batch = gl_WorkGroupID.z;
  uint base_a = p.offset_a + batch * p.stride_a;
  uint base_b = p.offset_b + batch * p.stride_b;

  // Rows/columns past the edge are clamped onto valid data; their results are not stored.
  uint row[TM];
  for (uint i = 0; i < TM; ++i) row[i] = min(m0 + i, p.M - 1);
  uint col[TN];
  for (uint j = 0; j < TN; ++j) col[j] = min(n0 + j, p.N - 1);
  // Vector starts along a contiguous M or N axis (that extent is a multiple of 4 then).
  uint row4[TM / 4];
  for (uint q = 0; q < TM / 4; ++q) row4[q] = min(m0 + 4 * q, p.M - 4);
  uint col4[TN4];
  for (uint q = 0; q < TN4; ++q) col4[q] = min(n0 + 4 * q, p.N - 4);

  vec4 acc[TM][TN4];
  for (uint i = 0; i < TM; ++i)
    for (uint j = 0; j < TN4; ++j) acc[i][j] = vec4(0.0);

  float a[TM][KU];
  vec4 b[KU][TN4];
  uint k_main = p.K - p.K % KU;
  for (uint k0 = 0; k0 < k_main; k0 += KU) {
    if (!TRANS_A) {  // A is M x K, contiguous along k
      for (uint i = 0; i < TM; ++i) {
        uint at = base_a + row[i] * p.lda + k0;
        if (VEC_A) {
          for (uint q = 0; q < KU / 4; ++q) {
            vec4 v = fetch_a4((at >> 2) + q);
            a[i][4 * q] = v.x; a[i][4 * q + 1] = v.y; a[i][4 * q + 2] = v.z; a[i][4 * q + 3] = v.w;
          }
        } else {
          for (uint kk = 0; kk < KU; ++kk) a[i][kk] = fetch_a(at + kk);
        }
      }
    } else {  // A is stored K x M, contiguous along m
      for (uint kk = 0; kk < KU; ++kk) {
        uint at = base_a + (k0 + kk) * p.lda;
        if (VEC_A) {
          for (uint q = 0; q < TM / 4; ++q) {
            vec4 v = fetch_a4((at + row4[q]) >> 2);
            a[4 * q][kk] = v.x; a[4 * q + 1][kk] = v.y; a[4 * q + 2][kk] = v.z; a[4 * q + 3][kk] = v.w;
          }
        } else {
          for (uint i = 0; i < TM; ++i) a[i][kk] = fetch_a(at + row[i]);
        }
      }
    }
    if (!TRANS_B) {  // B is K x N, contiguous along n
      for (uint kk = 0; kk < KU; ++kk) {
        uint at = base_b + (k0 + kk) * p.ldb;
        for (uint q = 0; q < TN4; ++q) {
          if (VEC_B) {
            b[kk][q] = fetch_b4((at + col4[q]) >> 2);
          } else {
            b[kk][q] = vec4(fetch_b(at + col[4 * q]), fetch_b(at + col[4 * q + 1]),
                            fetch_b(at + col[4 * q + 2]), fetch_b(at + col[4 * q + 3]));
          }
        }
      }
    } else {  // B is stored N x K, contiguous along k
      for (uint j = 0; j < TN; ++j) {
        uint at = base_b + col[j] * p.ldb + k0;
        for (uint q = 0; q < KU / 4; ++q) {
          vec4 v = VEC_B ? fetch_b4((at >> 2) + q)
                         : vec4(fetch_b(at + 4 * q), fetch_b(at + 4 * q + 1), fetch_b(at + 4 * q + 2),
                                fetch_b(at + 4 * q + 3));
          b[4 * q][j / 4][j % 4] = v.x;
          b[4 * q + 1][j / 4][j % 4] = v.y;
          b[4 * q + 2][j / 4][j % 4] = v.z;
          b[4 * q + 3][j / 4][j % 4] = v.w;
        }
      }
    }
    for (uint i = 0; i < TM; ++i)
      for (uint j = 0; j < TN4; ++j) {
        vec4 s = acc[i][j];
        for (uint kk = 0; kk < KU; ++kk) s += a[i][kk] * b[kk][j];
        acc[i][j] = s;
      }
  }

  // The k tail, one k at a time.
  for (uint k = k_main; k < p.K; ++k) {
    float at[TM];
    for (uint i = 0; i < TM; ++i)
      at[i] = fetch_a(base_a + (TRANS_A ? k * p.lda + row[i] : row[i] * p.lda + k));
    vec4 bt[TN4];
    for (uint q = 0; q < TN4; ++q)
      for (uint c = 0; c < 4; ++c) {
        uint n = col[4 * q + c];
        bt[q][c] = fetch_b(base_b + (TRANS_B ? n * p.ldb + k : k * p.ldb + n));
      }
    for (uint i = 0; i < TM; ++i)
      for (uint j = 0; j < TN4; ++j) acc[i][j] += at[i] * bt[j];
  }

  uint base_c = p.offset_c + batch * p.stride_c;
  for (uint i = 0; i < TM; ++i) {
    uint m = m0 + i;
    if (m >= p.M) break;
    for (uint j = 0; j < TN; ++j) {
      uint n = n0 + j;
      if (n >= p.N) break;
      uint at = base_c + m * p.ldc + n;
      float value = p.alpha * acc[i][j / 4][j % 4];
      // beta == 0 never reads C, so stale NaNs in the output cannot leak in.
      C[at] = p.beta == 0.0 ? value : value + p.beta * C[at];
    }
  }
}
