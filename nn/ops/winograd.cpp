#include "nn/ops/winograd.h"

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "runtime/fastdiv.h"
#include "runtime/gemm.h"
#include "runtime/tile_profile.h"
#include "shaders/common/winograd_push.h"

namespace vkg::nn {
namespace {

// winograd.comp's push block for a stage over `rows` rows of `columns` items.
shader::WinogradPush stage_push(const shader::WinogradPush& base, uint32_t rows, uint32_t columns) {
  shader::WinogradPush push = base;
  FastDivisor by_columns = fast_divisor(columns), by_batch = fast_divisor(base.batch);
  push.count = rows * columns;
  push.mul_columns = by_columns.multiplier;
  push.shifts_columns = by_columns.shifts;
  push.mul_batch = by_batch.multiplier;
  push.shifts_batch = by_batch.shifts;
  return push;
}

enum Stage : uint32_t { Weights, Input, Output, OutputGradient, WeightGradient };

// F(4, 3): six products per tile of four outputs.
constexpr uint32_t kComponents = 6;

shader::WinogradPush base_push(uint32_t n, uint32_t ci, uint32_t co, uint32_t t) {
  shader::WinogradPush base{};
  base.batch = n;
  base.in_channels = ci;
  base.out_channels = co;
  base.frames = t;
  base.tiles = t / 4;
  return base;
}

// One stage over `rows` rows of `columns` items (src -> dst; a bias only for the output).
void record_stage(Recording& rec, const char* op, Stage stage, const shader::WinogradPush& base,
                  uint32_t rows, uint32_t columns, const Arg& src, const Arg& dst,
                  const Tensor& bias = Tensor(), bool flipped = false, bool accumulate = false) {
  shader::WinogradPush push = stage_push(base, rows, columns);
  Arg s = src, d = dst;
  s.kind = Binding::TexelFloat4;
  s.offset = &push.offset_src;
  d.offset = &push.offset_dst;
  launch(rec, "winograd.comp", {s, {bias, Binding::TexelFloat, &push.offset_bias}, d},
         {stage, flipped, bias.buffer != nullptr, accumulate}, push,
         grid_stride_groups(rec.device(), push.count), op);
}

// V = B^T d of every row of x (channels ci), into a new scratch buffer.
const Buffer& transformed_input(Recording& rec, const char* op, const shader::WinogradPush& base,
                                const Tensor& x) {
  uint32_t ci = base.in_channels, n = base.batch, tiles = base.tiles;
  const Buffer& v = rec.scratch(uint64_t(kComponents) * ci * n * tiles * 4);
  record_stage(rec, op, Input, base, ci * n, tiles / 4, {x, Binding::TexelFloat4},
               {v, Binding::ReadWrite});
  return v;
}

// The GEMMs, one per component: C_u (M x N) = A_u (M x K) * B_u (K x N, or N x K).
void record_components(Recording& rec, const char* op, uint32_t m, uint32_t n, uint32_t k,
                       bool trans_b, const Buffer& a, const Buffer& b, const Buffer& c) {
  GemmShape shape;
  shape.m = m;
  shape.n = n;
  shape.k = k;
  shape.trans_b = trans_b;
  shape.batch = kComponents;
  shape.stride_a = m * k;
  shape.stride_b = k * n;
  shape.stride_c = m * n;
  record_gemm(rec, shape, a, b, c, op);
}

}  // namespace

// On lavapipe the decoders' layers (16 x 288 or 256 x 128 -> 16 x 256 x 128) ran at 1.4-1.6x
// the direct kernels' GFLOP/s this way (the `conv/vulkan/decoder conv1d` bench rows; a third of
// the time in the transforms). Small layers gain little over the transforms' extra passes;
// GPUs keep the direct kernels (not measured).
bool winograd_applies(const Device& device, uint32_t taps, const Conv1dParams& params,
                      const Tensor& in, const Tensor& out) {
  bool geometry = taps == 3 && params.stride == 1 && params.pad_left == 1 &&
                  params.pad_right == 1 && in.dim(2) % 16 == 0 && in.offset % 4 == 0 &&
                  out.offset % 4 == 0;
  if (!geometry) return false;
  if (params.kernels.winograd) return *params.kernels.winograd;
  uint32_t from = device.info().tiles->winograd_columns;
  return from && in.dim(1) >= 64 && out.dim(1) >= 64 && uint64_t(in.dim(0)) * in.dim(2) >= from;
}

void record_conv1d_winograd(Recording& rec, const char* op, const Tensor& x, const Tensor& w,
                            const Tensor& bias, const Tensor& y, bool flipped, bool accumulate) {
  uint32_t n = x.dim(0), ci = x.dim(1), co = y.dim(1);
  shader::WinogradPush base = base_push(n, ci, co, x.dim(2));
  uint32_t columns = n * base.tiles;
  const Buffer& u = rec.scratch(uint64_t(kComponents) * co * ci * 4);
  const Buffer& m = rec.scratch(uint64_t(kComponents) * co * columns * 4);
  using B = Binding;
  record_stage(rec, op, Weights, base, co, ci, {w, B::TexelFloat4}, {u, B::ReadWrite}, Tensor(),
               flipped);
  const Buffer& v = transformed_input(rec, op, base, x);
  record_components(rec, op, co, columns, ci, false, u, v, m);
  record_stage(rec, op, Output, base, co * n, base.tiles / 4, {m, B::TexelFloat4},
               {y, B::ReadWrite}, bias, false, accumulate);
}

void record_conv1d_winograd_weight_grad(Recording& rec, const char* op, const Tensor& x,
                                        const Tensor& dy, const Tensor& dw) {
  uint32_t n = x.dim(0), ci = x.dim(1), co = dy.dim(1);
  shader::WinogradPush base = base_push(n, ci, co, x.dim(2));
  uint32_t columns = n * base.tiles;
  const Buffer& p = rec.scratch(uint64_t(kComponents) * co * columns * 4);
  const Buffer& du = rec.scratch(uint64_t(kComponents) * co * ci * 4);
  using B = Binding;
  record_stage(rec, op, OutputGradient, base, co * n, base.tiles / 4, {dy, B::TexelFloat4},
               {p, B::ReadWrite});
  const Buffer& v = transformed_input(rec, op, base, x);
  record_components(rec, op, co, ci, columns, true, p, v, du);
  record_stage(rec, op, WeightGradient, base, co, ci, {du, B::TexelFloat4}, {dw, B::ReadWrite});
}

}  // namespace vkg::nn
