// Conv2d, Conv1d, ConvTranspose1d and Linear, forward and both backward passes, over the
// network's layer shapes (some with fewer channels to keep the CPU reference quick) and
// awkward ones: batch 1 and 3, channels 1 .. 257, lengths 1 .. 128, asymmetric padding,
// strides above the kernel, inputs narrower than the kernel, both GEMM tile sizes. Tensors sit at
// aligned and odd offsets inside larger buffers; accumulating variants start from random prior
// values.
#include <cmath>
#include <iterator>
#include <limits>

#include "conformance/families.h"
#include "nn/ops/conv.h"
#include "nn/ops/linear.h"
#include "nn/reference/conv.h"
#include "nn/reference/eltwise.h"

namespace vkg::conformance {
namespace {

using nn::reference::ConvShape;

enum class Op { Conv2d, Conv1d, ConvTranspose1d, Linear };
enum class Pass { Forward, Data, Weight };

struct Spec {
  Op op;
  ConvShape shape;
  nn::Conv2dParams conv2d;
  nn::Conv1dParams conv1d;
  nn::ConvTranspose1dParams transpose;
  nn::LinearParams linear;
};

// The spec with `kernels` forced, whichever op it is.
Spec forcing(Spec c, const nn::KernelChoices& kernels) {
  c.conv2d.kernels = c.conv1d.kernels = c.transpose.kernels = c.linear.kernels = kernels;
  return c;
}

// PyTorch shapes of x, weight and y for the op.
std::vector<uint32_t> x_shape(const Spec& c) {
  const ConvShape& s = c.shape;
  switch (c.op) {
    case Op::Conv2d:
      return {s.n, s.c, s.h, s.w};
    case Op::Linear:
      return {s.n, s.c};
    default:
      return {s.n, s.c, s.w};
  }
}
std::vector<uint32_t> w_shape(const Spec& c) {
  const ConvShape& s = c.shape;
  switch (c.op) {
    case Op::Conv2d:
      return {s.o, s.c, s.kh, s.kw};
    case Op::Conv1d:
      return {s.o, s.c, s.kw};
    case Op::ConvTranspose1d:
      return {s.c, s.o, s.kw};
    default:
      return {s.o, s.c};
  }
}
std::vector<uint32_t> y_shape(const Spec& c) {
  const ConvShape& s = c.shape;
  switch (c.op) {
    case Op::Conv2d:
      return {s.n, s.o, s.oh, s.ow};
    case Op::Linear:
      return {s.n, s.o};
    default:
      return {s.n, s.o, s.ow};
  }
}

// A tensor's values at `offset` inside a buffer of guards (a few after it too).
struct GuardedTensor {
  Buffer buffer;
  nn::Tensor tensor;
  std::vector<float> values;
  uint32_t offset;
};

GuardedTensor place(Device& device, std::vector<float> values, std::vector<uint32_t> shape,
                    uint32_t offset) {
  std::vector<float> all(offset + values.size() + 5, kGuard);
  std::copy(values.begin(), values.end(), all.begin() + offset);
  GuardedTensor p{Buffer::of<float>(device, all), {}, std::move(values), offset};
  p.tensor = nn::Tensor(p.buffer, std::move(shape), offset);
  return p;
}

// The output tensor's values, after checking that the guards around it are intact.
std::vector<float> region(const GuardedTensor& p) {
  check_guards(p.buffer, p.offset, p.offset + p.values.size(), "the output");
  std::vector<float> all = p.buffer.download<float>();
  return {all.begin() + p.offset, all.begin() + p.offset + p.values.size()};
}

void add_prior(std::vector<double>& want, std::vector<double>& scale,
               const std::vector<float>& prior) {
  for (size_t i = 0; i < want.size(); ++i) {
    want[i] += prior[i];
    scale[i] += std::abs(prior[i]);
  }
}

// The op's forward pass; `store` is the accumulate flag or an inference epilogue.
template <typename Store>
void record_forward(Recording& rec, const Spec& c, const GuardedTensor& x, const GuardedTensor& w,
                    const GuardedTensor& b, const GuardedTensor& y, const Store& store) {
  switch (c.op) {
    case Op::Conv2d:
      nn::record_conv2d(rec, x.tensor, w.tensor, b.tensor, y.tensor, c.conv2d, store);
      break;
    case Op::Conv1d:
      nn::record_conv1d(rec, x.tensor, w.tensor, b.tensor, y.tensor, c.conv1d, store);
      break;
    case Op::ConvTranspose1d:
      nn::record_conv_transpose1d(rec, x.tensor, w.tensor, b.tensor, y.tensor, c.transpose, store);
      break;
    case Op::Linear:
      nn::record_linear(rec, x.tensor, w.tensor, b.tensor, y.tensor, c.linear, store);
      break;
  }
}

// Tensors at `offset` (x, w) and a little after it (bias, output), or, quad-aligned, every
// one on a multiple of four floats past `offset` (as the Winograd path requires).
Result run(Device& device, const Spec& c, Pass pass, bool accumulate, uint32_t offset,
           uint32_t seed, const Tolerance& tol, bool quad_aligned = false) {
  namespace ref = nn::reference;
  const ConvShape& s = c.shape;
  bool transposed = c.op == Op::ConvTranspose1d;
  std::vector<float> x = random_floats(s.x_size(), seed + 1);
  std::vector<float> w = random_floats(s.w_size(), seed + 2);
  std::vector<float> b = random_floats(s.o, seed + 3);
  std::vector<float> y = random_floats(s.y_size(), seed + 4);  // dy, or y's prior value
  std::vector<float> prior_x = random_floats(s.x_size(), seed + 5);
  std::vector<float> prior_w = random_floats(s.w_size(), seed + 6);
  std::vector<float> prior_b = random_floats(s.o, seed + 7);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Outputs that are written (not accumulated) start as NaN: a kernel that reads them fails.
  auto poisoned = [&](const std::vector<float>& prior, bool keep) {
    return keep ? prior : std::vector<float>(prior.size(), nan);
  };

  Recording rec(device);
  std::vector<double> scale;
  if (pass == Pass::Forward) {
    GuardedTensor gx = place(device, x, x_shape(c), offset),
                  gw = place(device, w, w_shape(c), offset);
    GuardedTensor gb = place(device, b, {s.o}, offset + 1);
    GuardedTensor gy =
        place(device, poisoned(y, accumulate), y_shape(c), offset + (quad_aligned ? 4 : 2));
    record_forward(rec, c, gx, gw, gb, gy, accumulate);
    rec.submit();
    std::vector<double> want = transposed ? ref::conv_transpose<float>(s, x, w, b, &scale)
                                          : ref::conv<float>(s, x, w, b, &scale);
    if (accumulate) add_prior(want, scale, y);
    return compare(region(gy), want, tol, scale);
  }
  if (pass == Pass::Data) {
    GuardedTensor gdy = place(device, y, y_shape(c), offset),
                  gw = place(device, w, w_shape(c), offset);
    GuardedTensor gdx =
        place(device, poisoned(prior_x, accumulate), x_shape(c), offset + (quad_aligned ? 4 : 3));
    switch (c.op) {
      case Op::Conv2d:
        nn::record_conv2d_backward_data(rec, gdy.tensor, gw.tensor, gdx.tensor, c.conv2d,
                                        accumulate);
        break;
      case Op::Conv1d:
        nn::record_conv1d_backward_data(rec, gdy.tensor, gw.tensor, gdx.tensor, c.conv1d,
                                        accumulate);
        break;
      case Op::ConvTranspose1d:
        nn::record_conv_transpose1d_backward_data(rec, gdy.tensor, gw.tensor, gdx.tensor,
                                                  c.transpose, accumulate);
        break;
      case Op::Linear:
        nn::record_linear_backward_data(rec, gdy.tensor, gw.tensor, gdx.tensor, c.linear,
                                        accumulate);
        break;
    }
    rec.submit();
    std::vector<double> want = transposed
                                   ? ref::conv_transpose_backward_data<float>(s, y, w, &scale)
                                   : ref::conv_backward_data<float>(s, y, w, &scale);
    if (accumulate) add_prior(want, scale, prior_x);
    return compare(region(gdx), want, tol, scale);
  }
  // Weight and bias gradients always accumulate.
  GuardedTensor gx = place(device, x, x_shape(c), offset),
                gdy = place(device, y, y_shape(c), offset);
  GuardedTensor gdw = place(device, prior_w, w_shape(c), offset + 1);
  GuardedTensor gdb = place(device, prior_b, {s.o}, offset + 2);
  switch (c.op) {
    case Op::Conv2d:
      nn::record_conv2d_backward_weight(rec, gx.tensor, gdy.tensor, gdw.tensor, gdb.tensor,
                                        c.conv2d);
      break;
    case Op::Conv1d:
      nn::record_conv1d_backward_weight(rec, gx.tensor, gdy.tensor, gdw.tensor, gdb.tensor,
                                        c.conv1d);
      break;
    case Op::ConvTranspose1d:
      nn::record_conv_transpose1d_backward_weight(rec, gx.tensor, gdy.tensor, gdw.tensor,
                                                  gdb.tensor, c.transpose);
      break;
    case Op::Linear:
      nn::record_linear_backward_weight(rec, gx.tensor, gdy.tensor, gdw.tensor, gdb.tensor,
                                        c.linear);
      break;
  }
  rec.submit();
  std::vector<double> want_w = transposed
                                   ? ref::conv_transpose_backward_weight<float>(s, x, y, &scale)
                                   : ref::conv_backward_weight<float>(s, x, y, &scale);
  add_prior(want_w, scale, prior_w);
  Result r = compare(region(gdw), want_w, tol, scale);
  std::vector<double> scale_b;
  std::vector<double> want_b =
      nn::reference::bias_backward<float>(s.n, s.o, s.oh * s.ow, y, &scale_b);
  add_prior(want_b, scale_b, prior_b);
  r.merge(compare(region(gdb), want_b, tol, scale_b));
  return r;
}

// A forward pass with its inference epilogue: the activation (LeakyReLU of `slope`), then,
// with `normalize`, BatchNorm on running statistics away from 0 and 1.
Result run_epilogue(Device& device, const Spec& c, float slope, bool normalize, uint32_t offset,
                    uint32_t seed, const Tolerance& tol) {
  namespace ref = nn::reference;
  const ConvShape& s = c.shape;
  std::vector<float> x = random_floats(s.x_size(), seed + 1);
  std::vector<float> w = random_floats(s.w_size(), seed + 2);
  std::vector<float> b = random_floats(s.o, seed + 3);
  std::vector<float> gamma = random_floats(s.o, seed + 4, 0.5f, 2.0f);
  std::vector<float> beta = random_floats(s.o, seed + 5);
  std::vector<float> mean = random_floats(s.o, seed + 6, -0.5f, 0.5f);
  std::vector<float> var = random_floats(s.o, seed + 7, 0.3f, 1.5f);
  GuardedTensor gx = place(device, x, x_shape(c), offset),
                gw = place(device, w, w_shape(c), offset);
  GuardedTensor gb = place(device, b, {s.o}, offset + 1);
  GuardedTensor ggamma = place(device, gamma, {s.o}, offset + 2),
                gbeta = place(device, beta, {s.o}, offset + 3),
                gmean = place(device, mean, {s.o}, offset + 1),
                gvar = place(device, var, {s.o}, offset + 2);
  GuardedTensor gy =
      place(device, std::vector<float>(s.y_size(), std::numeric_limits<float>::quiet_NaN()),
            y_shape(c), offset + 2);
  nn::BatchNormTensors bn{ggamma.tensor, gbeta.tensor, gmean.tensor, gvar.tensor};
  nn::Epilogue<nn::BatchNormTensors> epilogue{slope, normalize ? &bn : nullptr};
  Recording rec(device);
  record_forward(rec, c, gx, gw, gb, gy, epilogue);
  rec.submit();
  std::vector<double> scale;
  std::vector<double> want = c.op == Op::ConvTranspose1d
                                 ? ref::conv_transpose<float>(s, x, w, b, &scale)
                                 : ref::conv<float>(s, x, w, b, &scale);
  uint64_t spatial = uint64_t(s.oh) * s.ow;
  for (size_t i = 0; i < want.size(); ++i) {
    double v = want[i] > 0 ? want[i] : slope * want[i];
    if (normalize) {
      size_t o = (i / spatial) % s.o;
      double k = gamma[o] / std::sqrt(double(var[o]) + 1e-5);
      v = (v - mean[o]) * k + beta[o];
      scale[i] = scale[i] * std::abs(k) + std::abs(mean[o] * k) + std::abs(beta[o]);
    }
    want[i] = v;
  }
  return compare(region(gy), want, tol, scale);
}

Spec conv2d(uint32_t n, uint32_t c, uint32_t h, uint32_t w, uint32_t o, uint32_t kh, uint32_t kw,
            nn::Conv2dParams p) {
  return {Op::Conv2d, nn::reference::conv2d_shape(n, c, h, w, o, kh, kw, p), p, {}, {}};
}

// A case of one pass (forward, backward-data or backward-weight) of `spec`. Each case takes
// the next seed, so its data is its own across the cases and the families.
void add_pass_case(std::vector<Case>& cases, uint32_t& seed, std::string kernel, std::string name,
                   const Tolerance& tol, const Spec& spec, Pass pass, bool accumulate,
                   uint32_t offset, bool quad_aligned = false) {
  uint32_t case_seed = seed;
  seed += 10;
  cases.push_back(
      {std::move(kernel), std::move(name), tol,
       [spec, pass, accumulate, offset, case_seed, quad_aligned](Device& d, const Tolerance& t) {
         return run(d, spec, pass, accumulate, offset, case_seed, t, quad_aligned);
       }});
}

// A case of the forward pass with the inference epilogue, seeded as add_pass_case.
void add_epilogue_case(std::vector<Case>& cases, uint32_t& seed, std::string kernel,
                       std::string name, const Tolerance& tol, const Spec& spec, float slope,
                       bool normalize, uint32_t offset) {
  uint32_t case_seed = seed;
  seed += 10;
  cases.push_back({std::move(kernel), std::move(name), tol,
                   [spec, slope, normalize, offset, case_seed](Device& d, const Tolerance& t) {
                     return run_epilogue(d, spec, slope, normalize, offset, case_seed, t);
                   }});
}

Spec conv1d(uint32_t n, uint32_t c, uint32_t t, uint32_t o, uint32_t k, nn::Conv1dParams p) {
  return {Op::Conv1d, nn::reference::conv1d_shape(n, c, t, o, k, p), {}, p, {}};
}
Spec conv_transpose1d(uint32_t n, uint32_t i, uint32_t l, uint32_t o, uint32_t k,
                      nn::ConvTranspose1dParams p) {
  return {Op::ConvTranspose1d, nn::reference::conv_transpose1d_shape(n, i, l, o, k, p), {}, {}, p};
}
Spec linear(uint32_t n, uint32_t i, uint32_t o) {
  return {Op::Linear, nn::reference::linear_shape(n, i, o), {}, {}, {}};
}

std::string describe(const Spec& c) {
  const ConvShape& s = c.shape;
  auto str = [](uint32_t v) { return std::to_string(v); };
  switch (c.op) {
    case Op::Conv2d:
      return "n=" + str(s.n) + " c=" + str(s.c) + " " + str(s.h) + "x" + str(s.w) +
             " o=" + str(s.o) + " k=" + str(s.kh) + "x" + str(s.kw) + " s=" + str(s.stride_h) +
             "," + str(s.stride_w) + " pad=" + str(c.conv2d.pad_top) + "," +
             str(c.conv2d.pad_bottom) + "," + str(c.conv2d.pad_left) + "," +
             str(c.conv2d.pad_right);
    case Op::Conv1d:
      return "n=" + str(s.n) + " c=" + str(s.c) + " t=" + str(s.w) + " o=" + str(s.o) +
             " k=" + str(s.kw) + " s=" + str(s.stride_w) + " pad=" + str(c.conv1d.pad_left) + "," +
             str(c.conv1d.pad_right);
    case Op::ConvTranspose1d:
      return "n=" + str(s.n) + " i=" + str(s.c) + " l=" + str(s.w) + " o=" + str(s.o) +
             " k=" + str(s.kw) + " s=" + str(s.stride_w) + " p=" + str(s.pad_left);
    default:
      return "n=" + str(s.n) + " i=" + str(s.c) + " o=" + str(s.o);
  }
}

}  // namespace

namespace {

// The shapes the model uses and awkward ones, each kernel forward and backward, and the fused
// epilogues, on the tile plan this device chooses.
void add_direct_cases(std::vector<Case>& cases, const Tolerance& tol, uint32_t& seed) {
  // One case a line (clang-format would pack them).
  // clang-format off
  std::vector<Spec> specs = {
      // audio.c1 .. c4 (c3 exactly; c2 and c4 with fewer channels), then awkward shapes.
      conv2d(1, 1, 128, 29, 32, 4, 4, {2, 2, 1, 1, 0, 0}),
      conv2d(1, 32, 64, 13, 33, 4, 4, {2, 2, 1, 1, 0, 0}),
      conv2d(1, 128, 32, 5, 256, 4, 4, {1, 1, 1, 2, 0, 0}),
      conv2d(3, 32, 32, 2, 13, 3, 1, {1, 1, 1, 1, 0, 0}),
      conv2d(3, 3, 7, 13, 13, 3, 2, {2, 1, 0, 1, 2, 0}),
      conv2d(1, 1, 1, 1, 1, 1, 1, {}),
      conv2d(3, 13, 65, 2, 32, 4, 1, {3, 1, 2, 0, 0, 1}),
      conv2d(1, 7, 9, 9, 7, 6, 6, {2, 2, 3, 3, 3, 3}),     // more than 32 taps
      conv2d(3, 3, 66, 29, 32, 4, 4, {1, 1, 1, 1, 1, 1}),  // the 16 x 16 tile
      conv2d(3, 5, 9, 6, 6, 3, 7, {2, 2, 1, 0, 3, 3}),     // dy narrower than the kernel
      conv2d(3, 8, 9, 7, 5, 3, 2, {1, 1, 1, 1, 0, 1}),     // 6 taps, 4-float weight rows
      conv2d(1, 4, 5, 5, 3, 1, 1, {}),
      conv2d(4, 1, 128, 29, 32, 4, 4, {2, 2, 1, 1, 0, 0}),  // audio.c1: split weight gradient
      // U-Net down (in training, then a layer of one inference window, its output too narrow
      // for the lanes' columns), decoders (the first over 16 frames, its input gradient that
      // narrow), discriminator, then awkward shapes.
      conv1d(3, 32, 128, 32, 4, {2, 1, 1}),
      conv1d(1, 256, 32, 256, 4, {2, 1, 1}),
      conv1d(1, 257, 65, 13, 4, {2, 1, 1}),
      conv1d(1, 256, 16, 128, 3, {1, 1, 1}),
      conv1d(1, 288, 64, 35, 3, {1, 1, 1}),
      conv1d(3, 256, 7, 10, 3, {1, 1, 1}),
      conv1d(3, 138, 64, 64, 4, {2, 1, 1}),
      conv1d(3, 256, 16, 1, 4, {1, 0, 0}),
      conv1d(1, 1, 1, 1, 1, {1, 0, 0}),
      conv1d(3, 3, 2, 3, 3, {1, 1, 1}),
      conv1d(1, 13, 7, 3, 5, {3, 2, 1}),
      conv1d(1, 3, 40, 2, 33, {1, 0, 0}),     // more than 32 taps
      conv1d(3, 24, 128, 257, 3, {1, 1, 1}),  // the 16 x 16 tile
      conv1d(3, 4, 1000, 3, 3, {1, 1, 1}),    // split weight and bias gradients
      // U-Net up (fewer output channels; then a layer of one inference window), then awkward
      // shapes.
      conv_transpose1d(3, 256, 8, 32, 4, {2, 1}),
      conv_transpose1d(1, 256, 16, 256, 4, {2, 1}),
      conv_transpose1d(1, 512, 64, 32, 4, {2, 1}),
      conv_transpose1d(3, 13, 7, 3, 3, {1, 0}),
      conv_transpose1d(1, 3, 65, 13, 5, {3, 2}),
      conv_transpose1d(3, 1, 1, 1, 1, {1, 0}),
      conv_transpose1d(1, 7, 2, 7, 4, {2, 1}),
      conv_transpose1d(3, 3, 7, 5, 2, {3, 0}),       // stride above the kernel: outputs with no tap
      conv_transpose1d(3, 32, 128, 257, 4, {2, 1}),  // the 16 x 16 tile
      conv_transpose1d(3, 5, 2, 4, 5, {2, 1}),       // input narrower than the kernel
      // pose MLP, then awkward shapes.
      linear(1, 59, 128),
      linear(3, 128, 128),
      linear(3, 128, 32),
      linear(1, 1, 1),
      linear(3, 13, 257),
      linear(17, 65, 7),
      linear(300, 33, 257),  // the 16 x 16 tile
  };
  // clang-format on

  for (size_t index = 0; index < specs.size(); ++index) {
    const Spec& spec = specs[index];
    static const char* names[] = {"conv2d", "conv1d", "conv_transpose1d", "linear"};
    std::string kernel = names[int(spec.op)];
    // Alternate 4-aligned offsets (vector fetches) and odd ones, plain and accumulating.
    uint32_t offset = index % 2 ? 3 : 4;
    bool accumulate = index % 3 == 1;
    std::string name = describe(spec) + (offset % 4 ? " odd offset" : "");
    auto add = [&](const std::string& suffix, Pass pass, bool acc) {
      add_pass_case(cases, seed, kernel + suffix, name + (acc ? " accumulate" : ""), tol, spec,
                    pass, acc, offset);
    };
    add("", Pass::Forward, accumulate);
    // The inference epilogue, cycling through LeakyReLU + BatchNorm, ReLU + BatchNorm and
    // LeakyReLU alone (no epilogue where a transposed conv's input is narrower than its taps:
    // that path refuses one).
    bool narrow = spec.op == Op::ConvTranspose1d &&
                  spec.shape.w < (spec.shape.kw + spec.shape.stride_w - 1) / spec.shape.stride_w;
    if (!narrow) {
      float slope = index % 3 == 1 ? 0.0f : 0.2f;
      bool normalize = index % 3 != 2;
      add_epilogue_case(cases, seed, kernel + "_epilogue",
                        name + (slope == 0 ? " relu" : " leaky") + (normalize ? " batchnorm" : ""),
                        tol, spec, slope, normalize, offset);
    }
    add("_backward_data", Pass::Data, !accumulate);
    add("_backward_weight", Pass::Weight, true);
  }
}

void add_tile_plan_cases(std::vector<Case>& cases, const Tolerance& tol, uint32_t& seed) {
  // Every tile plan on the awkward shapes, whatever this device would choose (as for GEMM):
  // the GPU's 4 x 4 tile, the CPU's 16 x 16 and 16 x 8 ones, and an odd 8 x 12 tile with a
  // 4-deep k step with x along the columns and along the rows. (The CPU's tall 32 x 16 tile
  // runs in the cases above on a CPU driver; forced on every shape its pipelines take lavapipe
  // ~20 s each to compile.)
  const std::pair<const char*, GemmTile> plans[] = {
      {"gpu4x4", {4, 4, 8, 16, 16}},
      {"cpu16x16", {16, 16, 8, 16, 8}},
      {"cpu16x8", {16, 8, 8, 8, 2}},
      {"tile8x12k4", {8, 12, 4, 3, 5}},
      {"tile8x12k4_rows_x", {8, 12, 4, 5, 3, true}},
  };
  // clang-format off
  const std::vector<Spec> awkward = {
      conv2d(3, 3, 7, 13, 13, 3, 2, {2, 1, 0, 1, 2, 0}),
      conv2d(1, 7, 9, 9, 7, 6, 6, {2, 2, 3, 3, 3, 3}),
      conv2d(3, 5, 9, 6, 6, 3, 7, {2, 2, 1, 0, 3, 3}),
      conv2d(3, 8, 9, 7, 5, 3, 2, {1, 1, 1, 1, 0, 1}),
      conv1d(1, 13, 7, 3, 5, {3, 2, 1}),
      conv1d(1, 3, 40, 2, 33, {1, 0, 0}),
      conv1d(3, 24, 20, 17, 3, {1, 1, 1}),
      conv_transpose1d(1, 3, 65, 13, 5, {3, 2}),
      conv_transpose1d(3, 3, 7, 5, 2, {3, 0}),
      conv_transpose1d(3, 12, 9, 20, 4, {2, 1}),
      linear(17, 65, 7),
  };
  // clang-format on
  // Each plan takes every other shape of each op (the first, third, ... for even plans, the
  // second, fourth, ... for odd ones; an op with one shape always), alternating aligned and odd
  // offsets (and, with odd ones, accumulation) within the op from its own starting parity. So
  // every plan still runs each op's three passes, at both offsets and with and without
  // accumulation where the op has two shapes, and every shape runs under two or three plans:
  // each (plan, shape) pair is a few pipelines, and a big tile's take lavapipe seconds each to
  // compile.
  static const char* names[] = {"conv2d", "conv1d", "conv_transpose1d", "linear"};
  for (uint32_t plan_index = 0; plan_index < std::size(plans); ++plan_index) {
    const auto& [plan_name, tile] = plans[plan_index];
    uint32_t group_begin = 0;
    while (group_begin < awkward.size()) {
      uint32_t group_end = group_begin;
      while (group_end < awkward.size() && awkward[group_end].op == awkward[group_begin].op)
        ++group_end;
      uint32_t group_size = group_end - group_begin, taken = 0;
      for (uint32_t k = 0; k < group_size; ++k) {
        if (group_size > 1 && (k + plan_index) % 2) continue;
        const Spec& spec = awkward[group_begin + k];
        bool odd = (taken++ + plan_index) % 2;
        uint32_t offset = odd ? 3 : 4;
        std::string kernel = std::string(names[int(spec.op)]) + "_" + plan_name;
        std::string name = describe(spec) + (odd ? " odd offset" : "");
        for (auto [suffix, pass] : {std::pair{"", Pass::Forward},
                                    {"_backward_data", Pass::Data},
                                    {"_backward_weight", Pass::Weight}}) {
          bool acc = pass == Pass::Weight || odd;
          add_pass_case(cases, seed, kernel + suffix, name + (acc ? " accumulate" : ""), tol,
                        forcing(spec, {.conv_tile = tile}), pass, acc, offset);
        }
      }
      group_begin = group_end;
    }
  }
}

void add_winograd_cases(std::vector<Case>& cases, const Tolerance& tol, uint32_t& seed) {
  // The Winograd F(4, 3) path of 3-tap, stride-1, padding-1 Conv1d layers (forward and both
  // gradients), forced on any device: the decoders' layers at batch 2, a single group of four
  // tiles (16 frames), single channels, odd channel counts.
  // clang-format off
  const std::vector<Spec> winograd = {
      conv1d(2, 288, 128, 256, 3, {1, 1, 1}),
      conv1d(2, 256, 128, 35, 3, {1, 1, 1}),
      conv1d(3, 64, 16, 64, 3, {1, 1, 1}),
      conv1d(1, 1, 16, 1, 3, {1, 1, 1}),
      conv1d(3, 13, 48, 7, 3, {1, 1, 1}),
      conv1d(1, 5, 144, 300, 3, {1, 1, 1}),
  };
  // clang-format on
  for (size_t index = 0; index < winograd.size(); ++index)
    for (auto [suffix, pass] : {std::pair{"", Pass::Forward},
                                {"_backward_data", Pass::Data},
                                {"_backward_weight", Pass::Weight}})
      for (bool acc : {false, true}) {
        if (pass == Pass::Weight && !acc) continue;  // parameter gradients always accumulate
        const Spec& spec = winograd[index];
        add_pass_case(cases, seed, std::string("conv1d_winograd") + suffix,
                      describe(spec) + (acc ? " accumulate" : ""), tol,
                      forcing(spec, {.winograd = true}), pass, acc, 4, true);
      }
}

void add_row_window_cases(std::vector<Case>& cases, const Tolerance& tol, uint32_t& seed) {
  // The row windows of conv.comp and conv_transpose.comp (4-float fetches of each channel's
  // consecutive inputs, taken by one-row shapes whose outputs, per phase, are a multiple of
  // the tile's width): Conv1d forward and, through conv_transpose.comp, backward-data;
  // ConvTranspose1d forward and, through conv.comp, backward-data. 1 to 4 taps, strides 1 to
  // 3, windows starting 0 to 3 floats into a texel (every left padding modulo 4, and for the
  // transposed convs both phases of paddings 1 and 5), and channel counts that give one or two
  // whole k steps (the windows) and then a k tail (single fetches), fewer and more output
  // channels than a tile. x lies at the buffer's start (the window before the first input lies
  // outside the buffer) or 4 floats in, there with accumulation.
  // clang-format off
  const std::vector<Spec> windows = {
      conv1d(2, 5, 128, 7, 3, {1, 1, 1}),
      conv1d(3, 11, 32, 17, 1, {1, 0, 0}),
      conv1d(3, 5, 16, 4, 2, {1, 1, 0}),
      conv1d(1, 9, 64, 20, 3, {1, 2, 0}),
      conv1d(2, 4, 48, 3, 4, {1, 3, 0}),
      conv1d(2, 5, 64, 5, 4, {2, 1, 1}),  // the U-Net's down layers
      conv1d(1, 5, 48, 6, 3, {3, 0, 0}),
      conv_transpose1d(2, 6, 16, 5, 4, {2, 1}),  // the U-Net's up layers
      conv_transpose1d(2, 7, 20, 5, 4, {2, 5}),
      conv_transpose1d(1, 9, 8, 7, 3, {1, 1}),
      conv_transpose1d(3, 11, 12, 4, 2, {2, 0}),
      conv_transpose1d(2, 6, 32, 5, 3, {1, 1}),
  };
  // clang-format on
  for (size_t index = 0; index < windows.size(); ++index) {
    const Spec& spec = windows[index];
    uint32_t offset = index % 2 ? 4 : 0;
    bool accumulate = offset != 0;
    std::string kernel =
        std::string(spec.op == Op::Conv1d ? "conv1d" : "conv_transpose1d") + "_row_window";
    std::string name = describe(spec) + (offset ? " offset 4" : " at the buffer's start") +
                       (accumulate ? " accumulate" : "");
    for (auto [suffix, pass] :
         {std::pair{"", Pass::Forward}, std::pair{"_backward_data", Pass::Data}}) {
      add_pass_case(cases, seed, kernel + suffix, name, tol, spec, pass, accumulate, offset);
    }
    add_epilogue_case(cases, seed, kernel + "_epilogue", describe(spec) + " leaky batchnorm", tol,
                      spec, 0.2f, true, offset);
  }
  // The CPU's 16 x 16 and 16 x 8 tiles, whatever this device plans for these small shapes
  // (every case above may take a 4-wide one): 16-column windows of three taps and four, and
  // 8-column ones of stride 2; the widened plan of the transposed convs' row windows, lanes
  // along the rows; and the lavapipe profiles' window blocks, 8 and 4 rows for the Conv1d and
  // 32 (one invocation along y) for the transposed conv.
  // clang-format off
  const std::pair<size_t, GemmTile> forced[] = {{0, {16, 16, 8, 16, 8}},
                                                {0, {8, 16, 8, 8, 2}},
                                                {0, {4, 16, 8, 8, 4}},
                                                {4, {16, 16, 8, 16, 8}},
                                                {5, {16, 8, 8, 8, 2}},
                                                {7, {16, 16, 8, 16, 8}},
                                                {7, {16, 16, 8, 8, 2, true}},
                                                {7, {32, 16, 8, 8, 1, true}}};
  // clang-format on
  for (const auto& [index, tile] : forced) {
    const Spec spec = forcing(windows[index], {.conv_tile = tile});
    add_pass_case(cases, seed,
                  std::string(spec.op == Op::Conv1d ? "conv1d" : "conv_transpose1d") +
                      "_row_window_forced_tile",
                  describe(spec) + " tile " + std::to_string(tile.tile_m) + "x" +
                      std::to_string(tile.tile_n) + (tile.rows_along_x ? " rows along x" : ""),
                  tol, spec, Pass::Forward, false, 0);
  }
}

}  // namespace

std::vector<Case> conv_cases() {
  // fp32 rounding of these sums stays below 1e-6 of their scale (observed 1-4e-7); 1e-5
  // leaves room for other devices yet fails a changed epsilon or a dropped term.
  const Tolerance tol{1e-7, 1e-5};
  std::vector<Case> cases;
  uint32_t seed = 3000;  // each case's data, distinct across the families
  add_direct_cases(cases, tol, seed);
  add_tile_plan_cases(cases, tol, seed);
  add_winograd_cases(cases, tol, seed);
  add_row_window_cases(cases, tol, seed);
  return cases;
}

}  // namespace vkg::conformance
