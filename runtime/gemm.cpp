#include "runtime/gemm.h"

#include <algorithm>
#include <stdexcept>

#include "runtime/device.h"
#include "runtime/tile_profile.h"
#include "shaders/common/gemm_push.h"

namespace vkg {
namespace {

GemmShape resolved(GemmShape s) {
  if (!s.lda) s.lda = s.trans_a ? s.m : s.k;
  if (!s.ldb) s.ldb = s.trans_b ? s.k : s.n;
  if (!s.ldc) s.ldc = s.n;
  return s;
}

// Elements a batched row-major operand of rows x cols (row stride ld) reaches.
uint64_t extent(uint32_t offset, uint32_t batch, uint32_t stride, uint32_t rows, uint32_t cols,
                uint32_t ld) {
  return uint64_t(offset) + uint64_t(batch - 1) * stride + uint64_t(rows - 1) * ld + cols;
}

void check_operand(const char* name, uint64_t needed, const Buffer& buffer, uint32_t ld,
                   uint32_t cols) {
  if (ld < cols)
    throw std::invalid_argument(std::string("gemm: ld") + name + " = " + std::to_string(ld) +
                                " is smaller than its row of " + std::to_string(cols));
  if (needed * 4 > buffer.size())
    throw std::invalid_argument(std::string("gemm: operand ") + name + " needs " +
                                std::to_string(needed) + " floats, its buffer holds " +
                                std::to_string(buffer.size() / 4));
}

bool aligned4(uint32_t ld, uint32_t offset, uint32_t stride, uint32_t batch) {
  return ld % 4 == 0 && offset % 4 == 0 && (batch == 1 || stride % 4 == 0);
}

// The bytes of operand A, B or C that the product reads or writes: from its first element to
// the end of its extent.
BufferRange operand_range(const Buffer& buffer, uint32_t offset, uint64_t extent) {
  return {buffer, uint64_t(offset) * 4, (extent - offset) * 4};
}

uint64_t extent_a(const GemmShape& s) {
  return extent(s.offset_a, s.batch, s.stride_a, s.trans_a ? s.k : s.m, s.trans_a ? s.m : s.k,
                s.lda);
}
uint64_t extent_b(const GemmShape& s) {
  return extent(s.offset_b, s.batch, s.stride_b, s.trans_b ? s.n : s.k, s.trans_b ? s.k : s.n,
                s.ldb);
}
uint64_t extent_c(const GemmShape& s) {
  return extent(s.offset_c, s.batch, s.stride_c, s.m, s.n, s.ldc);
}

// Whether an operand's binding fits the device's texel-buffer limit.
bool fits_texels(const DeviceInfo& info, const BufferRange& r) {
  BindingExtent e = binding_extent(info, Binding::TexelFloat, r);
  return (e.end - e.begin) / 4 <= info.max_texel_buffer_elements;
}

// Invocations along y (4 to 8) for a big block of tile_m rows each: the fewest padded rows,
// the most invocations among equals. 288 rows (a decoder's input gradient) take 6 x 16 = 96
// per workgroup, three exactly, instead of three blocks of 128 with a quarter wasted.
uint32_t fitted_local_y(uint32_t rows, uint32_t tile_m) {
  uint32_t best = 8;
  uint64_t best_rows = UINT64_MAX;
  for (uint32_t y = 8; y >= 4; --y) {
    uint64_t block = uint64_t(y) * tile_m, padded = (rows + block - 1) / block * block;
    if (padded < best_rows) best = y, best_rows = padded;
  }
  return best;
}

// The outputs a tile's workgroups compute for rows x columns, the padding past the edges
// included.
uint64_t computed_outputs(const GemmTile& tile, uint32_t rows, uint32_t columns) {
  Groups g = tile.groups(rows, columns);
  return uint64_t(g.x) * g.y * tile.block_m() * tile.block_n();
}

}  // namespace

Groups GemmTile::groups(uint32_t rows, uint32_t columns, uint32_t depth) const {
  uint32_t row_blocks = (rows + block_m() - 1) / block_m();
  uint32_t column_blocks = (columns + block_n() - 1) / block_n();
  return rows_along_x ? Groups{row_blocks, column_blocks, depth}
                      : Groups{column_blocks, row_blocks, depth};
}

std::vector<uint32_t> GemmTile::constants() const {
  return {local_x, local_y, tile_m, tile_n, k_unroll, rows_along_x};
}

GemmOutputSize gemm_output_size(uint32_t rows, uint32_t columns, uint32_t batch, uint32_t depth) {
  uint64_t outputs = uint64_t(rows) * columns * batch;
  if (outputs < 64 * 64 || outputs * depth < (uint64_t(1) << 20)) return GemmOutputSize::Tiny;
  return outputs >= 256 * 256 ? GemmOutputSize::Big : GemmOutputSize::Small;
}

GemmTile plan_gemm_tile(const Device& device, uint32_t rows, uint32_t columns, uint32_t batch,
                        uint32_t depth, bool gathered) {
  const DeviceInfo& info = device.info();
  const TileProfile& profile = *info.tiles;
  GemmTile tile;
  if (!profile.cpu) {
    tile.tile_m = profile.big_m;
    tile.tile_n = profile.big_n;
    tile.local_x = tile.local_y = 16;
    return tile;
  }
  // CPU drivers run a workgroup on one core, its x axis in the SIMD lanes (lavapipe: 8 at 256
  // bits). Big outputs: big register blocks.
  tile.k_unroll = profile.k_unroll;
  // Tiny work, 4 x 4 blocks: outputs under 64 x 64 values, or under 2^20 multiply-adds in
  // all (a width-16 network's layers; audio.c1 in an inference window). Such a dispatch takes
  // a few tenths of a millisecond on any block (audio.c1: 0.16 ms at 16 x 16, 0.24 at 4 x 4),
  // while a 16 x 16 block's pipeline (TM * TN * KU multiply-adds unrolled) takes lavapipe
  // 80-180 ms to create, in every process: 2.2 of the 3.6 s of a two-step width-16 `train`.
  const GemmOutputSize size = gemm_output_size(rows, columns, batch, depth);
  const bool tiny = size == GemmOutputSize::Tiny;
  if (size == GemmOutputSize::Big) {
    tile.tile_m = profile.big_m;
    tile.tile_n = profile.big_n;
    tile.local_x = 16;
    tile.local_y = fitted_local_y(rows, tile.tile_m);
    // Gathered operands: a taller block uses each gathered column value for more rows, while
    // the output still gives several workgroups.
    if (!gathered || !profile.gathered_m) return tile;
    GemmTile tall = tile;
    tall.tile_m = profile.gathered_m;
    tall.local_y = fitted_local_y(rows, tall.tile_m);
    Groups g = tall.groups(rows, columns, batch);
    return uint64_t(g.x) * g.y * g.z >= 4 ? tall : tile;
  }
  // Small outputs (one inference window): one SIMD width of invocations along x and 2 along
  // y, so that every core still gets several workgroups. An output narrower than the lanes'
  // columns gets x along its rows instead.
  uint32_t lanes = std::clamp(info.subgroup_size, 4u, 16u);
  tile.tile_m = tiny ? 4 : profile.small_m;
  tile.tile_n = tiny                                 ? 4
                : columns >= profile.small_n * lanes ? profile.small_n
                                                     : profile.small_n_narrow;
  tile.local_x = lanes;
  tile.local_y = tiny ? 8 : 2;
  if (columns < lanes * tile.tile_n) {
    tile.rows_along_x = true;
    tile.local_y = std::min(tile.local_y, (columns + tile.tile_n - 1) / tile.tile_n);
    return tile;
  }
  // Lanes along the columns pad them to whole blocks of lanes x tile_n. Where the lanes along
  // the rows, small_n_narrow columns each, compute fewer outputs in all, they take those
  // (audio.c2 in an inference window: 160 columns padded to 256 the first way, 0.9 -> 0.6 ms
  // at AVX-512 and at AVX2).
  if (!tiny) {
    GemmTile along_rows = tile;
    along_rows.tile_n = profile.small_n_narrow;
    along_rows.rows_along_x = true;
    if (computed_outputs(along_rows, rows, columns) < computed_outputs(tile, rows, columns))
      return along_rows;
  }
  return tile;
}

GemmPlan plan_gemm(const Device& device, const GemmShape& shape, const Buffer& a, const Buffer& b) {
  GemmShape s = resolved(shape);
  const DeviceInfo& info = device.info();
  GemmPlan plan;
  plan.texel = fits_texels(info, operand_range(a, s.offset_a, extent_a(s))) &&
               fits_texels(info, operand_range(b, s.offset_b, extent_b(s)));
  if (plan.texel) {
    plan.vec_a = aligned4(s.lda, s.offset_a, s.stride_a, s.batch) && (!s.trans_a || s.m % 4 == 0);
    plan.vec_b = aligned4(s.ldb, s.offset_b, s.stride_b, s.batch) && (s.trans_b || s.n % 4 == 0);
  }
  plan.tile = plan_gemm_tile(device, s.m, s.n, s.batch, s.k, false);
  return plan;
}

void record_gemm(Recording& rec, const GemmShape& shape, const Buffer& a, const Buffer& b,
                 const Buffer& c, std::string label, const GemmPlan* forced) {
  GemmShape s = resolved(shape);
  if (s.m == 0 || s.n == 0 || s.k == 0 || s.batch == 0)
    throw std::invalid_argument("gemm: M, N, K and batch must be at least 1");
  check_operand("A", extent_a(s), a, s.lda, s.trans_a ? s.m : s.k);
  check_operand("B", extent_b(s), b, s.ldb, s.trans_b ? s.k : s.n);
  check_operand("C", extent_c(s), c, s.ldc, s.n);

  Device& device = rec.device();
  const GemmPlan natural = plan_gemm(device, s, a, b);
  const GemmPlan plan = forced ? *forced : natural;
  if (plan.tile.tile_m % 4 || plan.tile.tile_n % 4 || plan.tile.k_unroll % 4 ||
      (!plan.texel && (plan.vec_a || plan.vec_b)))
    throw std::invalid_argument(
        "gemm: invalid plan (tiles must be multiples of 4; no vector loads without texels)");
  if (plan.vec_a && !natural.vec_a) throw std::invalid_argument("gemm: A is not 4-aligned");
  if (plan.vec_b && !natural.vec_b) throw std::invalid_argument("gemm: B is not 4-aligned");
  PipelineDesc desc;
  desc.shader = plan.texel ? "gemm.comp" : "gemm_ssbo.comp";
  Binding input = plan.texel ? Binding::TexelFloat : Binding::Read;
  desc.bindings = {plan.vec_a ? Binding::TexelFloat4 : input,
                   plan.vec_b ? Binding::TexelFloat4 : input, Binding::ReadWrite};
  desc.constants = plan.tile.constants();
  desc.constants.insert(desc.constants.end(), {s.trans_a, s.trans_b, plan.vec_a, plan.vec_b});
  desc.push_bytes = sizeof(shader::GemmPush);
  const Pipeline& pipeline = device.pipelines().get(desc);

  // Each operand binds only the bytes it spans; the shader counts from its binding's start.
  const DeviceInfo& info = device.info();
  BufferRange ranges[] = {operand_range(a, s.offset_a, extent_a(s)),
                          operand_range(b, s.offset_b, extent_b(s)),
                          operand_range(c, s.offset_c, extent_c(s))};
  shader::GemmPush push{s.m,
                        s.n,
                        s.k,
                        s.lda,
                        s.ldb,
                        s.ldc,
                        binding_element_offset(info, desc.bindings[0], ranges[0]),
                        binding_element_offset(info, desc.bindings[1], ranges[1]),
                        binding_element_offset(info, desc.bindings[2], ranges[2]),
                        s.stride_a,
                        s.stride_b,
                        s.stride_c,
                        s.alpha,
                        s.beta};
  rec.dispatch(pipeline, ranges, plan.tile.groups(s.m, s.n, s.batch), &push, sizeof(push),
               label.empty() ? "gemm" : std::move(label));
}

}  // namespace vkg
