#include "nn/ops/winograd.h"

#include <optional>
#include <stdexcept>

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "runtime/fastdiv.h"
#include "runtime/gemm.h"
#include "shaders/common/winograd_push.h"

namespace vkg::nn {
namespace {

std::optional<bool>& forced_winograd() {
  static std::optional<bool> forced;
  return forced;
}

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

}  // namespace

bool winograd_geometry(uint32_t taps, const Conv1dParams& params, const Tensor& x,
                       const Tensor& y) {
  return taps == 3 && params.stride == 1 && params.pad_left == 1 && params.pad_right == 1 &&
         x.dim(2) % 8 == 0 && x.offset % 4 == 0 && y.offset % 4 == 0;
}

// On lavapipe the decoders' layers (16 x 288 or 256 x 128 -> 16 x 256 x 128) ran 1.3-1.6x
// faster this way (the GEMM at the kernels' rate, the transforms a few percent). Small layers
// gain nothing over the transforms' extra passes; GPUs keep the direct kernels (unmeasured).
bool winograd_pays(const Device& device, uint32_t batch, uint32_t in_channels,
                   uint32_t out_channels, uint32_t frames) {
  if (forced_winograd()) return *forced_winograd();
  return device.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU && in_channels >= 64 &&
         out_channels >= 64 && uint64_t(batch) * frames >= 256;
}

void record_conv1d_winograd(Recording& rec, const char* op, const Tensor& x, const Tensor& w,
                            const Tensor& bias, const Tensor& y, bool flipped, bool accumulate) {
  Device& device = rec.device();
  uint32_t n = x.dim(0), ci = x.dim(1), t = x.dim(2), co = y.dim(1);
  uint32_t tiles = t / 2, columns = n * tiles;
  const Buffer& u = rec.scratch(uint64_t(4) * co * ci * 4);
  const Buffer& v = rec.scratch(uint64_t(4) * ci * columns * 4);
  const Buffer& m = rec.scratch(uint64_t(4) * co * columns * 4);
  shader::WinogradPush base{};
  base.batch = n;
  base.in_channels = ci;
  base.out_channels = co;
  base.frames = t;
  base.tiles = tiles;
  using B = Binding;
  enum Stage : uint32_t { Weights, Input, Output };
  shader::WinogradPush weights = stage_push(base, co, ci);
  launch(rec, "winograd.comp",
         {{w, B::Read, &weights.offset_src}, {Tensor(), B::Read}, {u, B::ReadWrite}},
         {Weights, flipped, false, false}, weights, grid_stride_groups(device, weights.count), op);
  shader::WinogradPush input = stage_push(base, ci * n, tiles / 4);
  launch(rec, "winograd.comp",
         {{x, B::Read, &input.offset_src}, {Tensor(), B::Read}, {v, B::ReadWrite}},
         {Input, false, false, false}, input, grid_stride_groups(device, input.count), op);

  GemmShape shape;
  shape.m = co;
  shape.n = columns;
  shape.k = ci;
  shape.batch = 4;
  shape.stride_a = co * ci;
  shape.stride_b = ci * columns;
  shape.stride_c = co * columns;
  record_gemm(rec, shape, u, v, m, op);

  shader::WinogradPush output = stage_push(base, co * n, tiles / 4);
  bool has_bias = bias.buffer != nullptr;
  launch(rec, "winograd.comp",
         {{m, B::Read, &output.offset_src},
          {bias, B::Read, &output.offset_bias},
          {y, B::ReadWrite, &output.offset_dst}},
         {Output, false, has_bias, accumulate}, output, grid_stride_groups(device, output.count),
         op);
}

ForcedWinograd::ForcedWinograd(bool use) {
  if (forced_winograd()) throw std::logic_error("ForcedWinograd: a choice is already forced");
  forced_winograd() = use;
}

ForcedWinograd::~ForcedWinograd() {
  forced_winograd().reset();
}

}  // namespace vkg::nn
