#include "nn/ops/conv.h"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "nn/ops/launch.h"
#include "nn/ops/reduce.h"
#include "nn/ops/winograd.h"
#include "runtime/device.h"
#include "runtime/fastdiv.h"
#include "runtime/gemm.h"
#include "runtime/tile_profile.h"
#include "shaders/common/col2im_push.h"
#include "shaders/common/conv_bias_grad_push.h"
#include "shaders/common/conv_push.h"
#include "shaders/common/conv_transpose_push.h"
#include "shaders/common/conv_weight_grad_push.h"

namespace vkg::nn {
namespace {

// Every convolution here is a Conv2d-shaped problem: x N x C x H x W, kernel KH x KW, output
// N x O x OH x OW (Conv1d and Linear use H = 1 and 1 x 1 kernels).
struct Geometry {
  uint32_t n, c, h, w;
  uint32_t o, oh, ow;
  uint32_t kh, kw;
  uint32_t stride_h, stride_w;
  uint32_t pad_top, pad_left;
};

// The geometry members that conv.comp and conv_weight_grad.comp's push blocks share.
template <typename Push>
void set_geometry(Push& p, const Geometry& g) {
  p.N = g.n;
  p.C = g.c;
  p.H = g.h;
  p.W = g.w;
  p.O = g.o;
  p.OH = g.oh;
  p.OW = g.ow;
  p.stride_h = g.stride_h;
  p.stride_w = g.stride_w;
  p.pad_top = int32_t(g.pad_top);
  p.pad_left = int32_t(g.pad_left);
}

bool has(const Tensor& t) {
  return t.buffer != nullptr;
}

void check_bias(const char* op, const Tensor& bias, uint32_t channels) {
  if (has(bias)) expect_shape(op, "bias", bias, {channels});
}

// What a kernel gets of its epilogue: the BatchNorm tensors (none without one), the
// specialization constants (ACTIVATE, SLOPE, NORMALIZE: conv_epilogue.glsl) and the eps,
// after checking the shapes.
struct EpilogueArgs {
  BatchNormTensors bn;
  std::vector<uint32_t> constants{0, 0, 0};
  float eps = 0;
};

EpilogueArgs epilogue_args(const char* op, const Epilogue<BatchNormTensors>* epilogue,
                           uint32_t channels) {
  EpilogueArgs e;
  if (!epilogue) return e;
  e.constants = {1, std::bit_cast<uint32_t>(epilogue->slope), epilogue->bn != nullptr};
  if (epilogue->bn) {
    e.bn = *epilogue->bn;
    expect_shape(op, "BatchNorm weight", e.bn.gamma, {channels});
    expect_shape(op, "BatchNorm bias", e.bn.beta, {channels});
    expect_shape(op, "BatchNorm running_mean", e.bn.running_mean, {channels});
    expect_shape(op, "BatchNorm running_var", e.bn.running_var, {channels});
    e.eps = BatchNormOptions{}.eps;
  }
  return e;
}

void expect_rank(const char* op, const char* name, const Tensor& t, uint32_t rank) {
  if (t.rank() != rank)
    throw std::invalid_argument(std::string(op) + ": " + name + " has shape " + t.shape_string() +
                                ", expected rank " + std::to_string(rank));
}

// `tall_allowed`: the kernel may take plan_gemm_tile's taller block for gathered operands.
GemmTile plan_conv_tile(const Device& device, const KernelChoices& kernels, uint32_t rows,
                        uint32_t columns, uint32_t depth, bool tall_allowed = true) {
  if (kernels.conv_tile) return *kernels.conv_tile;
  return plan_gemm_tile(device, rows, columns, 1, depth, tall_allowed);
}

// The tile's constants, then a kernel's own.
std::vector<uint32_t> kernel_constants(const GemmTile& tile, std::initializer_list<uint32_t> own) {
  std::vector<uint32_t> constants = tile.constants();
  constants.insert(constants.end(), own);
  return constants;
}

// A kernel's own constants, then the epilogue's, then any that follow the epilogue's ids.
std::vector<uint32_t> with_epilogue(std::vector<uint32_t> constants, const EpilogueArgs& e,
                                    std::initializer_list<uint32_t> after = {}) {
  constants.insert(constants.end(), e.constants.begin(), e.constants.end());
  constants.insert(constants.end(), after);
  return constants;
}

// A kernel's own bindings, then the epilogue's four (conv_epilogue.glsl's bindings 4-7), with
// their offsets and eps going into the push block both kernels share the member names of.
template <typename Push>
std::vector<Arg> with_epilogue(std::vector<Arg> args, const EpilogueArgs& e, Push& push) {
  using B = Binding;
  args.insert(args.end(), {{e.bn.gamma, B::TexelFloat, &push.offset_gamma},
                           {e.bn.beta, B::TexelFloat, &push.offset_beta},
                           {e.bn.running_mean, B::TexelFloat, &push.offset_mean},
                           {e.bn.running_var, B::TexelFloat, &push.offset_var}});
  push.eps = e.eps;
  return args;
}

// A small output read through row windows in small_n-column blocks that its columns fill along
// the lanes (the decoders' layers in an inference window) takes the profile's small_window_m
// rows a block and small_window_local_y invocations along y.
GemmTile shortened_for_row_windows(const Device& device, GemmTile tile, const Geometry& g,
                                   uint32_t columns) {
  const TileProfile& profile = *device.info().tiles;
  if (!profile.cpu || !profile.small_window_m || tile.rows_along_x ||
      tile.tile_n != profile.small_n ||
      gemm_output_size(g.o, columns, 1, g.c * g.kh * g.kw) != GemmOutputSize::Small ||
      columns % tile.block_n() != 0)
    return tile;
  tile.tile_m = profile.small_window_m;
  tile.local_y = profile.small_window_local_y;
  return tile;
}

// conv.comp's tile for g, and whether it reads x's rows through windows (ROW_WINDOW: rows whose
// every block of tile_n columns lies in one sample, read as 4-float texels with x and each
// channel's row 4-aligned; a channel's taps per k step, so the k step becomes a multiple of
// them; a window's inside-mask is 32 bits).
struct ConvKernelPlan {
  GemmTile tile;
  bool row_window;
};

ConvKernelPlan plan_conv_kernel(const Device& device, const KernelChoices& kernels,
                                const Geometry& g, const Tensor& x) {
  uint32_t columns = g.n * g.oh * g.ow;
  GemmTile tile = plan_conv_tile(device, kernels, g.o, columns, g.c * g.kh * g.kw);
  bool row_window = g.h == 1 && g.kh == 1 && g.pad_top == 0 && g.kw <= 4 && x.offset % 4 == 0 &&
                    g.w % 4 == 0 && g.ow % tile.tile_n == 0 &&
                    g.stride_w * (tile.tile_n - 1) + g.kw <= 32;
  if (row_window && !kernels.conv_tile) tile = shortened_for_row_windows(device, tile, g, columns);
  if (row_window && tile.k_unroll % g.kw != 0) tile.k_unroll = 4 * g.kw;
  return {tile, row_window};
}

// conv.comp: y (+)= conv(x, w) + bias, or y = epilogue(conv(x, w) + bias).
void dispatch_conv(Recording& rec, const char* op, const Tensor& x, const Tensor& w,
                   const Tensor& bias, const Tensor& y, const Geometry& g,
                   const KernelChoices& kernels, bool accumulate,
                   const Epilogue<BatchNormTensors>* epilogue = nullptr) {
  Device& device = rec.device();
  check_texel_limit(device, op, "x", x);
  check_texel_limit(device, op, "weight", w);
  if (has(bias)) check_texel_limit(device, op, "bias", bias);
  shader::ConvPush push{};
  set_geometry(push, g);
  EpilogueArgs e = epilogue_args(op, epilogue, g.o);
  uint32_t k = g.c * g.kh * g.kw;
  bool vec_w = k % 4 == 0 && w.offset % 4 == 0;
  uint32_t columns = g.n * g.oh * g.ow;
  const auto [tile, row_window] = plan_conv_kernel(device, kernels, g, x);
  uint32_t window_shift = (4 - g.pad_left % 4) % 4;
  using B = Binding;
  launch(rec, "conv.comp",
         with_epilogue({{x, row_window ? B::TexelFloat4 : B::TexelFloat, &push.offset_x},
                        {w, vec_w ? B::TexelFloat4 : B::TexelFloat, &push.offset_w},
                        {bias, B::TexelFloat, &push.offset_b},
                        {y, B::ReadWrite, &push.offset_y}},
                       e, push),
         with_epilogue(
             kernel_constants(tile, {g.kh, g.kw, vec_w, has(bias), accumulate, g.kh * g.kw <= 32}),
             e, {row_window, row_window ? window_shift : 0, row_window ? g.stride_w : 1}),
         push, tile.groups(g.o, columns), op);
}

// conv_transpose for inputs narrower than the taps a phase has along x, where
// conv_transpose.comp would mostly multiply zeros and a direct kernel must gather both
// operands element by element (audio.c3's backward-data: dy is 2 wide, the kernel 4).
// Instead the GEMM kernel, with its plain 4-float fetches, forms each product once,
//   cols[n][iy][ix][o][kh][kw] = sum_c x[n][c][iy][ix] * w[c][o][kh][kw]
// (per sample: x[n] read as the transpose of C x H*W, times w as C x O*KH*KW), into a
// scratch buffer of the recording, and col2im.comp sums the taps of each output.
void dispatch_conv_transpose_columns(Recording& rec, const char* op, const Tensor& x,
                                     const Tensor& w, const Tensor& bias, const Tensor& y,
                                     const Geometry& g, bool accumulate) {
  Device& device = rec.device();
  uint32_t positions = g.h * g.w, taps = g.o * g.kh * g.kw;
  const Buffer& cols = rec.scratch(uint64_t(g.n) * positions * taps * 4);
  check_texel_limit(device, op, "the GEMM's columns", cols);
  GemmShape shape;
  shape.m = positions;
  shape.n = taps;
  shape.k = g.c;
  shape.trans_a = true;
  shape.batch = g.n;
  shape.stride_a = g.c * positions;
  shape.stride_c = positions * taps;
  shape.offset_a = x.offset;
  shape.offset_b = w.offset;
  GemmPlan plan = plan_gemm(device, shape, *x.buffer, *w.buffer);
  // A sample has few positions (64 for audio.c3): halve the workgroup's rows while half of
  // them still cover it, or most of each block would compute rows past the edge. Along x
  // (many taps) it stays as planned: 4 wide ran at half speed on lavapipe.
  GemmTile& tile = plan.tile;
  if (!tile.rows_along_x)
    while (tile.local_y > 1 && tile.tile_m * (tile.local_y / 2) >= positions) tile.local_y /= 2;
  record_gemm(rec, shape, *x.buffer, *w.buffer, cols, op, &plan);

  shader::Col2imPush push{g.h, g.o, g.oh, g.pad_top, 0, 0};
  bool vec = g.kw % 4 == 0;
  launch(rec, "col2im.comp",
         {{cols, vec ? Binding::TexelFloat4 : Binding::TexelFloat},
          {bias, Binding::TexelFloat, &push.offset_b},
          {y, Binding::ReadWrite, &push.offset_y}},
         {g.kh, g.kw, g.stride_h, g.stride_w, g.w, g.ow, g.pad_left, vec, has(bias), accumulate},
         push, Groups{(g.o + 63) / 64, g.oh, g.n}, op);
}

// conv_transpose.comp's ROW_WINDOW: one row (the Conv1d shapes), x and each channel's row
// 4-aligned, and in every phase a multiple of tile_n outputs a sample, so that each block's
// columns are consecutive outputs of one sample; a window's inside-mask is 32 bits and a k
// step at most 16 (a channel's taps per step).
bool transpose_row_window(const Geometry& g, const Tensor& x, uint32_t tile_n, uint32_t taps) {
  if (g.h != 1 || g.kh != 1 || g.stride_h != 1 || g.pad_top != 0 || x.offset % 4 != 0 ||
      g.w % 4 != 0 || taps > 4 || tile_n + taps - 1 > 32)
    return false;
  for (uint32_t rx = 0; rx < g.stride_w; ++rx) {
    uint32_t first = (rx + g.stride_w - g.pad_left % g.stride_w) % g.stride_w;
    uint32_t outputs = first < g.ow ? (g.ow - first + g.stride_w - 1) / g.stride_w : 0;
    if (outputs % tile_n != 0) return false;
  }
  return true;
}

// What conv_transpose.comp computes: a transposed convolution layer's forward, or a
// convolution's input gradient.
enum class TransposeUse { Layer, InputGradient };

// Row windows make B's loads cheap, so A's are what a block's width spreads: a CPU plan whose
// output is too narrow for small_n columns per lane (it took small_n_narrow) gets small_n
// columns with the lanes along its rows, where it has the rows for them and the windows still
// hold. The U-Net's up layers in one inference window: 15 % less time. A profile with
// small_transposed_m makes such blocks of a strided ConvTranspose1d layer (the up layers, where
// it was measured; not the input gradients this kernel also computes) that many rows tall, one
// invocation along y, where the rows fill the lanes at that height.
GemmTile widened_for_row_windows(const Device& device, GemmTile tile, const Geometry& g,
                                 const Tensor& x, uint32_t taps, TransposeUse use) {
  const TileProfile& profile = *device.info().tiles;
  const uint32_t lanes = tile.local_x;
  const uint32_t tall = use == TransposeUse::Layer ? profile.small_transposed_m : 0;
  if (!profile.cpu || tile.tile_n != profile.small_n_narrow || tile.tile_m != profile.small_m ||
      !transpose_row_window(g, x, profile.small_n, taps))
    return tile;
  if (tall && g.stride_w > 1 && g.o >= lanes * tall) {
    tile.tile_m = tall;
    tile.local_y = 1;
  } else if (tile.rows_along_x || g.o < lanes * tile.tile_m) {
    return tile;
  }
  tile.tile_n = profile.small_n;
  tile.rows_along_x = true;
  return tile;
}

// conv_transpose.comp's tile for g and how it reads its operands: its taps per phase and
// columns in the largest phase, row windows of x, and 4-float fetches of w (VEC_TAPS: a
// (c, o) pair's four taps; VEC_ROWS: four output channels' taps).
struct TransposeKernelPlan {
  GemmTile tile;
  uint32_t taps, columns;
  bool row_window, vec_taps, vec_rows;
};

TransposeKernelPlan plan_conv_transpose_kernel(const Device& device, const KernelChoices& kernels,
                                               const Geometry& g, const Tensor& x, const Tensor& w,
                                               TransposeUse use) {
  TransposeKernelPlan plan;
  uint32_t phases = g.stride_h * g.stride_w;
  plan.columns =
      g.n * ((g.oh + g.stride_h - 1) / g.stride_h) * ((g.ow + g.stride_w - 1) / g.stride_w);
  const uint32_t taps =
      ((g.kh + g.stride_h - 1) / g.stride_h) * ((g.kw + g.stride_w - 1) / g.stride_w);
  plan.taps = taps;
  // Whole channels of taps per k block: 12 k for 3 or 6 taps.
  uint32_t rows_unroll = taps == 3 || taps == 6 ? 12 : 8;
  bool rows_fit = phases == 1 && g.o % 4 == 0 && w.offset % 4 == 0 && rows_unroll % taps == 0;
  // 32 x 16 accumulators with 12 k of operands pass the ~256 vec4 registers and spill.
  GemmTile& tile = plan.tile;
  tile = plan_conv_tile(device, kernels, g.o, plan.columns, g.c * taps,
                        !(rows_fit && rows_unroll > 8));
  if (!kernels.conv_tile) tile = widened_for_row_windows(device, tile, g, x, taps, use);
  plan.row_window = transpose_row_window(g, x, tile.tile_n, taps);
  if (plan.row_window && tile.k_unroll % taps != 0) tile.k_unroll = 4 * taps;
  plan.vec_taps = g.kh * g.kw == 4 && w.offset % 4 == 0 && tile.k_unroll % taps == 0;
  plan.vec_rows = !plan.vec_taps && rows_fit;
  if (plan.vec_rows) tile.k_unroll = rows_unroll;
  return plan;
}

// conv_transpose.comp: y (+)= conv_transpose(x, w) + bias, x N x C x H x W, w C x O x KH x
// KW, y N x O x OH x OW; the geometry's stride and padding are the transposed conv's.
void dispatch_conv_transpose(Recording& rec, const char* op, TransposeUse use, const Tensor& x,
                             const Tensor& w, const Tensor& bias, const Tensor& y,
                             const Geometry& g, const KernelChoices& kernels, bool accumulate,
                             const Epilogue<BatchNormTensors>* epilogue = nullptr) {
  Device& device = rec.device();
  check_texel_limit(device, op, "input", x);
  check_texel_limit(device, op, "weight", w);
  if (has(bias)) check_texel_limit(device, op, "bias", bias);
  if (g.w < (g.kw + g.stride_w - 1) / g.stride_w) {
    if (epilogue)
      throw std::invalid_argument(std::string(op) + ": an input " + std::to_string(g.w) +
                                  " wide, narrower than the kernel's taps per stride, takes "
                                  "no epilogue");
    dispatch_conv_transpose_columns(rec, op, x, w, bias, y, g, accumulate);
    return;
  }
  shader::ConvTransposePush push{g.n, g.c, g.h, g.w, g.o, g.oh, g.ow, g.pad_top, g.pad_left};
  EpilogueArgs e = epilogue_args(op, epilogue, g.o);
  uint32_t phases = g.stride_h * g.stride_w;
  bool all_taps = g.kh % g.stride_h == 0 && g.kw % g.stride_w == 0;
  const TransposeKernelPlan plan = plan_conv_transpose_kernel(device, kernels, g, x, w, use);
  const GemmTile& tile = plan.tile;
  const uint32_t taps = plan.taps, columns = plan.columns;
  const bool row_window = plan.row_window, vec_taps = plan.vec_taps, vec_rows = plan.vec_rows;
  using B = Binding;
  launch(
      rec, "conv_transpose.comp",
      with_epilogue({{x, row_window ? B::TexelFloat4 : B::TexelFloat, &push.offset_x},
                     {w, vec_taps || vec_rows ? B::TexelFloat4 : B::TexelFloat, &push.offset_w},
                     {bias, B::TexelFloat, &push.offset_b},
                     {y, B::ReadWrite, &push.offset_y}},
                    e, push),
      with_epilogue(kernel_constants(tile, {g.kh, g.kw, g.stride_h, g.stride_w, has(bias),
                                            accumulate, vec_taps, all_taps, taps <= 32, vec_rows}),
                    e, {row_window}),
      push, tile.groups(g.o, columns, phases), op);
}

// conv_weight_grad.comp: dw += dL/dw of y = conv(x, w) for the gradient dy of y.
void dispatch_weight_grad(Recording& rec, const char* op, const Tensor& x, const Tensor& dy,
                          const Tensor& dw, const Geometry& g, const KernelChoices& kernels) {
  Device& device = rec.device();
  check_texel_limit(device, op, "x", x);
  check_texel_limit(device, op, "dy", dy);
  uint32_t p = g.oh * g.ow;
  FastDivisor by_p = fast_divisor(p), by_ow = fast_divisor(g.ow);
  bool vec_dy = p % 4 == 0 && dy.offset % 4 == 0;
  uint32_t columns = g.c * g.kh * g.kw;
  GemmTile tile = plan_conv_tile(device, kernels, g.o, columns, g.n * p);
  Groups groups = tile.groups(g.o, columns);
  // Few output blocks over a long reduction (audio.c1: one block, 13 312 terms): split the
  // reduction along z, each split a whole number of k steps.
  uint32_t terms = g.n * p;
  uint32_t splits = reduction_splits(device, kernels, uint64_t(groups.x) * groups.y, terms, 512);
  uint32_t chunk = terms;
  if (splits > 1) {
    chunk = (terms + splits - 1) / splits;
    chunk = (chunk + tile.k_unroll - 1) / tile.k_unroll * tile.k_unroll;
    splits = (terms + chunk - 1) / chunk;
  }
  groups.z = splits;
  const Buffer* partials =
      splits > 1 ? &rec.scratch(uint64_t(splits) * g.o * columns * 4) : nullptr;
  shader::ConvWeightGradPush push{};
  set_geometry(push, g);
  push.mul_p = by_p.multiplier;
  push.shifts_p = by_p.shifts;
  push.mul_ow = by_ow.multiplier;
  push.shifts_ow = by_ow.shifts;
  push.k_chunk = chunk;
  launch(rec, "conv_weight_grad.comp",
         {{x, Binding::TexelFloat, &push.offset_x},
          {dy, vec_dy ? Binding::TexelFloat4 : Binding::TexelFloat, &push.offset_dy},
          partials ? Arg(*partials, Binding::ReadWrite, &push.offset_dw)
                   : Arg(dw, Binding::ReadWrite, &push.offset_dw)},
         kernel_constants(tile, {g.kh, g.kw, vec_dy, partials != nullptr}), push, groups, op);
  if (partials) record_reduce_partials(rec, *partials, splits, dw, op);
}

// The geometry of a Conv2d from x and w, checking the shapes of x, w, and the output.
Geometry conv2d_geometry(const char* op, const Tensor& x, const Tensor& w, const Tensor& y,
                         const char* y_name, const Conv2dParams& q) {
  expect_rank(op, "x", x, 4);
  expect_rank(op, "weight", w, 4);
  if (q.stride_h == 0 || q.stride_w == 0)
    throw std::invalid_argument(std::string(op) + ": stride must be at least 1");
  Geometry g{};
  g.n = x.dim(0);
  g.c = x.dim(1);
  g.h = x.dim(2);
  g.w = x.dim(3);
  g.o = w.dim(0);
  g.kh = w.dim(2);
  g.kw = w.dim(3);
  expect_shape(op, "weight", w, {g.o, g.c, g.kh, g.kw});
  g.oh = conv_output_size(g.h, g.kh, q.stride_h, q.pad_top, q.pad_bottom);
  g.ow = conv_output_size(g.w, g.kw, q.stride_w, q.pad_left, q.pad_right);
  expect_shape(op, y_name, y, {g.n, g.o, g.oh, g.ow});
  g.stride_h = q.stride_h;
  g.stride_w = q.stride_w;
  g.pad_top = q.pad_top;
  g.pad_left = q.pad_left;
  return g;
}

Conv2dParams as_2d(const Conv1dParams& q) {
  return {1, q.stride, 0, 0, q.pad_left, q.pad_right, q.kernels};
}

void expect_rank3(const char* op, const Tensor& x, const Tensor& w, const Tensor& y,
                  const char* x_name, const char* y_name) {
  expect_rank(op, x_name, x, 3);
  expect_rank(op, "weight", w, 3);
  expect_rank(op, y_name, y, 3);
}

// Checks a Conv1d's shapes in its own (3-d) terms before it runs as a Conv2d with H = 1.
void check_conv1d(const char* op, const Tensor& x, const Tensor& w, const Tensor& y,
                  const char* x_name, const char* y_name, const Conv1dParams& q) {
  expect_rank3(op, x, w, y, x_name, y_name);
  expect_shape(op, "weight", w, {w.dim(0), x.dim(1), w.dim(2)});
  uint32_t t = conv_output_size(x.dim(2), w.dim(2), q.stride, q.pad_left, q.pad_right);
  expect_shape(op, y_name, y, {x.dim(0), w.dim(0), t});
}

// N x C x T as the N x C x 1 x T tensor of a Conv2d.
Tensor as_4d(const Tensor& t) {
  return t.view({t.dim(0), t.dim(1), 1, t.dim(2)});
}

}  // namespace

uint32_t conv_output_size(uint32_t length, uint32_t kernel, uint32_t stride, uint32_t pad_lo,
                          uint32_t pad_hi) {
  uint64_t padded = uint64_t(length) + pad_lo + pad_hi;
  if (kernel == 0 || stride == 0 || padded < kernel)
    throw std::invalid_argument("conv: kernel " + std::to_string(kernel) +
                                " does not fit an input of " + std::to_string(length) +
                                " padded by (" + std::to_string(pad_lo) + ", " +
                                std::to_string(pad_hi) + ")");
  return static_cast<uint32_t>((padded - kernel) / stride + 1);
}

uint32_t conv_transpose_output_size(uint32_t length, uint32_t kernel, uint32_t stride,
                                    uint32_t padding) {
  int64_t out = (int64_t(length) - 1) * stride - 2 * int64_t(padding) + kernel;
  if (length == 0 || kernel == 0 || stride == 0 || out <= 0)
    throw std::invalid_argument("conv_transpose: input " + std::to_string(length) + ", kernel " +
                                std::to_string(kernel) + ", stride " + std::to_string(stride) +
                                ", padding " + std::to_string(padding) + " give no output");
  return static_cast<uint32_t>(out);
}

void record_conv2d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const Conv2dParams& params, bool accumulate) {
  Geometry g = conv2d_geometry("conv2d", x, w, y, "y", params);
  check_bias("conv2d", bias, g.o);
  dispatch_conv(rec, "conv2d", x, w, bias, y, g, params.kernels, accumulate);
}

void record_conv2d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const Conv2dParams& params,
                   const Epilogue<BatchNormTensors>& epilogue) {
  Geometry g = conv2d_geometry("conv2d", x, w, y, "y", params);
  check_bias("conv2d", bias, g.o);
  dispatch_conv(rec, "conv2d", x, w, bias, y, g, params.kernels, false, &epilogue);
}

void record_conv2d_backward_data(Recording& rec, const Tensor& dy, const Tensor& w,
                                 const Tensor& dx, const Conv2dParams& params, bool accumulate) {
  const char* op = "conv2d_backward_data";
  Geometry g = conv2d_geometry(op, dx, w, dy, "dy", params);
  // dx = conv_transpose(dy, w): input channels O, output channels C, and the forward
  // geometry's stride and padding (the weight O x C x kH x kW is read as in x out).
  Geometry t = g;
  t.c = g.o;
  t.h = g.oh;
  t.w = g.ow;
  t.o = g.c;
  t.oh = g.h;
  t.ow = g.w;
  dispatch_conv_transpose(rec, op, TransposeUse::InputGradient, dy, w, Tensor(), dx, t,
                          params.kernels, accumulate);
}

void record_conv2d_backward_weight(Recording& rec, const Tensor& x, const Tensor& dy,
                                   const Tensor& dw, const Tensor& db, const Conv2dParams& params) {
  const char* op = "conv2d_backward_weight";
  Geometry g = conv2d_geometry(op, x, dw, dy, "dy", params);
  check_bias(op, db, g.o);
  dispatch_weight_grad(rec, op, x, dy, dw, g, params.kernels);
  if (has(db)) record_bias_backward(rec, dy.view({g.n, g.o, g.oh * g.ow}), db, params.kernels);
}

void record_conv1d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const Conv1dParams& params, bool accumulate) {
  const char* op = "conv1d";
  check_conv1d(op, x, w, y, "x", "y", params);
  Geometry g = conv2d_geometry(op, as_4d(x), as_4d(w), as_4d(y), "y", as_2d(params));
  check_bias(op, bias, g.o);
  if (winograd_applies(rec.device(), w.dim(2), params, x, y))
    return record_conv1d_winograd(rec, op, x, w, bias, y, false, accumulate);
  dispatch_conv(rec, op, as_4d(x), as_4d(w), bias, as_4d(y), g, params.kernels, accumulate);
}

void record_conv1d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const Conv1dParams& params,
                   const Epilogue<BatchNormTensors>& epilogue) {
  const char* op = "conv1d";
  check_conv1d(op, x, w, y, "x", "y", params);
  Geometry g = conv2d_geometry(op, as_4d(x), as_4d(w), as_4d(y), "y", as_2d(params));
  check_bias(op, bias, g.o);
  dispatch_conv(rec, op, as_4d(x), as_4d(w), bias, as_4d(y), g, params.kernels, false, &epilogue);
}

void record_conv1d_backward_data(Recording& rec, const Tensor& dy, const Tensor& w,
                                 const Tensor& dx, const Conv1dParams& params, bool accumulate) {
  const char* op = "conv1d_backward_data";
  check_conv1d(op, dx, w, dy, "dx", "dy", params);
  // Stride 1, padding 1, 3 taps: dx is the same convolution of dy with the kernel
  // transposed and flipped.
  if (winograd_applies(rec.device(), w.dim(2), params, dy, dx))
    return record_conv1d_winograd(rec, op, dy, w, Tensor(), dx, true, accumulate);
  record_conv2d_backward_data(rec, as_4d(dy), as_4d(w), as_4d(dx), as_2d(params), accumulate);
}

void record_conv1d_backward_weight(Recording& rec, const Tensor& x, const Tensor& dy,
                                   const Tensor& dw, const Tensor& db, const Conv1dParams& params) {
  const char* op = "conv1d_backward_weight";
  check_conv1d(op, x, dw, dy, "x", "dy", params);
  if (winograd_applies(rec.device(), dw.dim(2), params, x, dy)) {
    check_bias(op, db, dy.dim(1));
    record_conv1d_winograd_weight_grad(rec, op, x, dy, dw);
    if (has(db)) record_bias_backward(rec, dy, db, params.kernels);
    return;
  }
  record_conv2d_backward_weight(rec, as_4d(x), as_4d(dy), as_4d(dw), db, as_2d(params));
}

namespace {

// ConvTranspose1d x N x I x L, w I x O x k, y N x O x L_out as the transposed-conv geometry.
Geometry conv_transpose1d_geometry(const char* op, const Tensor& x, const Tensor& w,
                                   const Tensor& y, const char* x_name, const char* y_name,
                                   const ConvTranspose1dParams& q) {
  expect_rank3(op, x, w, y, x_name, y_name);
  Geometry g{};
  g.n = x.dim(0);
  g.c = x.dim(1);
  g.h = 1;
  g.w = x.dim(2);
  g.o = w.dim(1);
  g.kh = 1;
  g.kw = w.dim(2);
  expect_shape(op, "weight", w, {g.c, g.o, g.kw});
  g.oh = 1;
  g.ow = conv_transpose_output_size(g.w, g.kw, q.stride, q.padding);
  expect_shape(op, y_name, y, {g.n, g.o, g.ow});
  g.stride_h = 1;
  g.stride_w = q.stride;
  g.pad_top = 0;
  g.pad_left = q.padding;
  return g;
}

}  // namespace

void record_conv_transpose1d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                             const Tensor& y, const ConvTranspose1dParams& params,
                             bool accumulate) {
  const char* op = "conv_transpose1d";
  Geometry g = conv_transpose1d_geometry(op, x, w, y, "x", "y", params);
  check_bias(op, bias, g.o);
  dispatch_conv_transpose(rec, op, TransposeUse::Layer, as_4d(x), as_4d(w), bias, as_4d(y), g,
                          params.kernels, accumulate);
}

void record_conv_transpose1d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                             const Tensor& y, const ConvTranspose1dParams& params,
                             const Epilogue<BatchNormTensors>& epilogue) {
  const char* op = "conv_transpose1d";
  Geometry g = conv_transpose1d_geometry(op, x, w, y, "x", "y", params);
  check_bias(op, bias, g.o);
  dispatch_conv_transpose(rec, op, TransposeUse::Layer, as_4d(x), as_4d(w), bias, as_4d(y), g,
                          params.kernels, false, &epilogue);
}

void record_conv_transpose1d_backward_data(Recording& rec, const Tensor& dy, const Tensor& w,
                                           const Tensor& dx, const ConvTranspose1dParams& params,
                                           bool accumulate) {
  const char* op = "conv_transpose1d_backward_data";
  Geometry t = conv_transpose1d_geometry(op, dx, w, dy, "dx", "dy", params);
  // dx = conv1d(dy, w) with the weight I x O x k read as out x in, same stride and padding.
  Geometry g{t.n, t.o, 1, t.ow, t.c, 1, t.w, 1, t.kw, 1, t.stride_w, 0, t.pad_left};
  dispatch_conv(rec, op, as_4d(dy), as_4d(w), Tensor(), as_4d(dx), g, params.kernels, accumulate);
}

void record_conv_transpose1d_backward_weight(Recording& rec, const Tensor& x, const Tensor& dy,
                                             const Tensor& dw, const Tensor& db,
                                             const ConvTranspose1dParams& params) {
  const char* op = "conv_transpose1d_backward_weight";
  Geometry t = conv_transpose1d_geometry(op, x, dw, dy, "x", "dy", params);
  check_bias(op, db, t.o);
  // dw[i][o][j] += sum x[n][i][l] dy[n][o][l * stride - padding + j]: the weight gradient of
  // the conv1d dy -> x (channels O -> I), with x in the role of that conv's output gradient.
  Geometry g{t.n, t.o, 1, t.ow, t.c, 1, t.w, 1, t.kw, 1, t.stride_w, 0, t.pad_left};
  dispatch_weight_grad(rec, op, as_4d(dy), as_4d(x), as_4d(dw), g, params.kernels);
  if (has(db)) record_bias_backward(rec, dy, db, params.kernels);
}

void record_bias_backward(Recording& rec, const Tensor& dy, const Tensor& db,
                          const KernelChoices& kernels) {
  const char* op = "bias_backward";
  if (dy.rank() < 2)
    throw std::invalid_argument(std::string(op) + ": dy has shape " + dy.shape_string() +
                                ", expected N x O or N x O x T");
  uint32_t t = dy.numel() / (dy.dim(0) * dy.dim(1));
  expect_shape(op, "db", db, {dy.dim(1)});
  uint32_t n = dy.dim(0), o = dy.dim(1), terms = n * t;
  // One invocation per channel (64 a workgroup), split along the batch and time when the
  // channels give too few workgroups.
  uint32_t splits = reduction_splits(rec.device(), kernels, (o + 63) / 64, terms, 256);
  uint32_t chunk = (terms + splits - 1) / splits;
  const Buffer* partials = splits > 1 ? &rec.scratch(uint64_t(splits) * o * 4) : nullptr;
  shader::ConvBiasGradPush push{n, o, t, 0, 0, chunk};
  launch(rec, "conv_bias_grad.comp",
         {{dy, Binding::TexelFloat, &push.offset_dy},
          partials ? Arg(*partials, Binding::ReadWrite, &push.offset_db)
                   : Arg(db, Binding::ReadWrite, &push.offset_db)},
         {uint32_t(partials != nullptr)}, push, Groups{(o + 63) / 64, splits}, op);
  if (partials) record_reduce_partials(rec, *partials, splits, db, op);
}

GemmTile conv1d_tile(const Device& device, const Tensor& x, const Tensor& w, const Tensor& y,
                     const Conv1dParams& params) {
  const char* op = "conv1d";
  check_conv1d(op, x, w, y, "x", "y", params);
  Geometry g = conv2d_geometry(op, as_4d(x), as_4d(w), as_4d(y), "y", as_2d(params));
  return plan_conv_kernel(device, params.kernels, g, as_4d(x)).tile;
}

GemmTile conv_transpose1d_tile(const Device& device, const Tensor& x, const Tensor& w,
                               const Tensor& y, const ConvTranspose1dParams& params) {
  Geometry g = conv_transpose1d_geometry("conv_transpose1d", x, w, y, "x", "y", params);
  return plan_conv_transpose_kernel(device, params.kernels, g, as_4d(x), as_4d(w),
                                    TransposeUse::Layer)
      .tile;
}

}  // namespace vkg::nn
