#pragma once
// C = alpha * op(A) * op(B) + beta * C on the device, batched with element strides.
// Matrices are row-major float32; op(X) is X or its transpose. beta == 0 never reads C.
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/buffer.h"
#include "runtime/recorder.h"

namespace vkg {

struct GemmShape {
  uint32_t m = 1, n = 1, k = 1;
  bool trans_a = false;                // A is stored K x M instead of M x K
  bool trans_b = false;                // B is stored N x K instead of K x N
  uint32_t lda = 0, ldb = 0, ldc = 0;  // row strides in elements; 0 = packed
  uint32_t batch = 1;
  uint32_t stride_a = 0, stride_b = 0, stride_c = 0;  // elements between batch entries
  uint32_t offset_a = 0, offset_b = 0, offset_c = 0;  // elements
  float alpha = 1.0f, beta = 0.0f;

  uint64_t flops() const { return 2ull * m * n * k * batch; }
};

// The register tile and workgroup shape of gemm_tile.glsl (its specialization constants 0-5);
// every kernel built on the tile takes its plan from plan_gemm_tile.
struct GemmTile {  // tile sizes must be multiples of 4
  uint32_t tile_m = 16, tile_n = 16, k_unroll = 8;
  uint32_t local_x = 16, local_y = 8;
  bool rows_along_x = false;  // the workgroup's x axis along the output's rows, y along columns
  // Output rows and columns per workgroup.
  uint32_t block_m() const { return tile_m * (rows_along_x ? local_x : local_y); }
  uint32_t block_n() const { return tile_n * (rows_along_x ? local_y : local_x); }
  // Workgroups that cover a rows x columns output, `depth` deep along z.
  Groups groups(uint32_t rows, uint32_t columns, uint32_t depth = 1) const;
  std::vector<uint32_t> constants() const;  // specialization constants 0-5
};

// The tile for `batch` outputs of rows x columns, each a sum over `depth` products, on this
// device, from the device's tile profile (runtime/tile_profile.h). `gathered`: the operands are
// gathered from tensors as they load (implicit-GEMM convolutions), which costs more per element
// than a matrix's plain fetches, so a CPU driver may get a taller block.
GemmTile plan_gemm_tile(const Device& device, uint32_t rows, uint32_t columns, uint32_t batch,
                        uint32_t depth, bool gathered);

// Which of plan_gemm_tile's three regimes an output falls in on a CPU driver: tiny (under 64 x
// 64 values, or under 2^20 multiply-adds in all), big (at least 256 x 256 values), or small
// between them (the layers of one inference window).
enum class GemmOutputSize { Tiny, Small, Big };
GemmOutputSize gemm_output_size(uint32_t rows, uint32_t columns, uint32_t batch, uint32_t depth);

// Which kernel variant and tile a shape gets on this device (exposed for bench and tests).
struct GemmPlan {
  bool texel = true;                  // operands through texel buffers (else storage buffers)
  bool vec_a = false, vec_b = false;  // 4-float texel fetches along the contiguous axis
  GemmTile tile;
};

GemmPlan plan_gemm(const Device& device, const GemmShape& shape, const Buffer& a, const Buffer& b);

// Validates the shape against the buffers (throws naming the operand) and records one
// dispatch, with plan_gemm's choice unless `plan` forces one (the conformance suite runs
// every variant on every device).
void record_gemm(Recording& rec, const GemmShape& shape, const Buffer& a, const Buffer& b,
                 const Buffer& c, std::string label = {}, const GemmPlan* plan = nullptr);

}  // namespace vkg
