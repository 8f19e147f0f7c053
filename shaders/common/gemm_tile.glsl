// Register-blocked GEMM core shared by every GEMM-shaped kernel: the explicit-matrix GEMM
// (gemm_matrix.glsl) and the implicit-GEMM convolutions (conv*.comp), whose operands are
// gathered from tensors as they are loaded. Each invocation owns a TM x TN block of the
// output and keeps it in vec4 registers; KU values of k are loaded per iteration and each
// accumulator receives all its KU updates back to back (faster on CPU drivers than
// interleaving). No shared memory and no barriers: on lavapipe register blocking wins.
//
// The including shader defines the operand loads, called with the block's k range:
//   void tile_load(uint k0)     tile_a[i][kk] = A(row i of the block, k0 + kk) and
//                               tile_b[kk][q] = B(k0 + kk, columns 4q .. 4q+3 of the block)
//                               for every kk < KU (the caller guarantees k0 + KU <= K)
//   void tile_load_one(uint k)  the same for one k, into tile_a[i][0] and tile_b[0][q]
// then calls tile_multiply(K) and stores tile_acc[i][q] (columns 4q .. 4q+3). Rows and
// columns past the output's edge must still load finite values (clamp them onto valid
// data); their results are simply not stored.

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint TM = 16;  // rows of the output per invocation, multiple of 4
layout(constant_id = 3) const uint TN = 16;  // columns per invocation, multiple of 4
layout(constant_id = 4) const uint KU = 8;   // k per main-loop iteration, multiple of 4
// The workgroup's x axis runs along the output's rows and y along its columns (by default the
// reverse). CPU drivers fill their SIMD lanes along x: an output only a few columns wide
// keeps them busy this way.
layout(constant_id = 5) const bool ROWS_ALONG_X = false;
// Constant ids from 6 on belong to the including shader.

const uint TN4 = TN / 4;

float tile_a[TM][KU];
vec4 tile_b[KU][TN4];
vec4 tile_acc[TM][TN4];

void tile_load(uint k0);
void tile_load_one(uint k);

// The first output row and column of this invocation's block.
uint tile_m0() { return (ROWS_ALONG_X ? gl_GlobalInvocationID.x : gl_GlobalInvocationID.y) * TM; }
uint tile_n0() { return (ROWS_ALONG_X ? gl_GlobalInvocationID.y : gl_GlobalInvocationID.x) * TN; }

// tile_acc = the block's products summed over k in [k_begin, k_end), in k order (KU at a
// time from k_begin, then the tail one by one).
void tile_multiply_range(uint k_begin, uint k_end) {
  for (uint i = 0; i < TM; ++i)
    for (uint j = 0; j < TN4; ++j) tile_acc[i][j] = vec4(0.0);
  uint k_main = k_end - (k_end - k_begin) % KU;
  for (uint k0 = k_begin; k0 < k_main; k0 += KU) {
    tile_load(k0);
    for (uint i = 0; i < TM; ++i)
      for (uint j = 0; j < TN4; ++j) {
        vec4 s = tile_acc[i][j];
        for (uint kk = 0; kk < KU; ++kk) s += tile_a[i][kk] * tile_b[kk][j];
        tile_acc[i][j] = s;
      }
  }
  // The k tail, one k at a time.
  for (uint k = k_main; k < k_end; ++k) {
    tile_load_one(k);
    for (uint i = 0; i < TM; ++i)
      for (uint j = 0; j < TN4; ++j) tile_acc[i][j] += tile_a[i][0] * tile_b[0][j];
  }
}

void tile_multiply(uint K) { tile_multiply_range(0, K); }
