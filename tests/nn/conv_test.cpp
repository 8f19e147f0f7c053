// Conv2d, Conv1d, ConvTranspose1d and Linear: small cases computed by hand (so that the GPU
// kernels and the CPU references cannot share a misreading of PyTorch's semantics), the
// backward kernels against central differences of the CPU forward reference, gradient
// accumulation, output sizes and shape errors. The wide sweep over shapes is in the
// conformance suite.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "nn/ops/conv.h"
#include "nn/ops/linear.h"
#include "nn/ops/winograd.h"
#include "nn/reference/conv.h"
#include "runtime/fastdiv.h"
#include "tests/common/finite_difference.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using reference::ConvShape;
using testing_support::device;

// A device tensor holding `values`.
struct DeviceTensor {
  DeviceTensor(const std::vector<float>& values, std::vector<uint32_t> shape)
      : buffer(Buffer::of<float>(device(), values)), tensor(buffer, std::move(shape)) {}
  std::vector<float> read() const { return buffer.download<float>(); }
  Buffer buffer;
  Tensor tensor;
};

void expect_values(const std::vector<float>& got, const std::vector<float>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_FLOAT_EQ(got[i], want[i]) << "element " << i;
}

TEST(ConvHand, Conv2dAsymmetricPaddingAndStride) {
  // x = 1..16 as 4 x 4, w = [[1, 2], [3, 4]], bias 0.5, stride 2, padding top 1, bottom 0,
  // left 0, right 1. OH = floor((4 + 1 + 0 - 2) / 2) + 1 = 2, OW = floor((4 + 0 + 1 - 2) / 2)
  // + 1 = 2. Output (oh, ow) reads rows 2oh-1 .. 2oh and columns 2ow .. 2ow+1:
  //   (0,0): row -1 is padding; 3*x[0][0] + 4*x[0][1] = 3 + 8 = 11
  //   (0,1): 3*x[0][2] + 4*x[0][3] = 9 + 16 = 25
  //   (1,0): 1*5 + 2*6 + 3*9 + 4*10 = 84
  //   (1,1): 1*7 + 2*8 + 3*11 + 4*12 = 104          (+ 0.5 each)
  std::vector<float> xv(16);
  for (int i = 0; i < 16; ++i) xv[i] = float(i + 1);
  DeviceTensor x(xv, {1, 1, 4, 4}), w({1, 2, 3, 4}, {1, 1, 2, 2}), b({0.5f}, {1});
  DeviceTensor y(std::vector<float>(4), {1, 1, 2, 2});
  Recording rec(device());
  record_conv2d(rec, x.tensor, w.tensor, b.tensor, y.tensor, {2, 2, 1, 0, 0, 1});
  rec.submit();
  expect_values(y.read(), {11.5f, 25.5f, 84.5f, 104.5f});
}

TEST(ConvHand, Conv1dIsCrossCorrelation) {
  // x = [1 2 3 4 5], w = [1 0 -1], stride 2, padding 1: T_out = floor((5 + 2 - 3) / 2) + 1
  // = 3, output t reads x[2t-1 .. 2t+1] unflipped: x[2t-1] - x[2t+1] = [0-2, 2-4, 4-0].
  DeviceTensor x({1, 2, 3, 4, 5}, {1, 1, 5}), w({1, 0, -1}, {1, 1, 3}), b({0}, {1});
  DeviceTensor y(std::vector<float>(3), {1, 1, 3});
  // Backward with dy = [1 0 0]: only output 0 = x[-1] - x[1] depends on anything, so
  // dx = [0 -1 0 0 0], dw = [x[-1] x[0] x[1]] = [0 1 2], db = 1.
  DeviceTensor dy({1, 0, 0}, {1, 1, 3}), dx(std::vector<float>(5, 7.0f), {1, 1, 5});
  DeviceTensor dw(std::vector<float>(3), {1, 1, 3}), db(std::vector<float>(1), {1});
  Recording rec(device());
  record_conv1d(rec, x.tensor, w.tensor, b.tensor, y.tensor, {2, 1, 1});
  record_conv1d_backward_data(rec, dy.tensor, w.tensor, dx.tensor, {2, 1, 1});
  record_conv1d_backward_weight(rec, x.tensor, dy.tensor, dw.tensor, db.tensor, {2, 1, 1});
  rec.submit();
  expect_values(y.read(), {-2, -2, 4});
  expect_values(dx.read(), {0, -1, 0, 0, 0});
  expect_values(dw.read(), {0, 1, 2});
  expect_values(db.read(), {1});
}

TEST(ConvHand, ConvTranspose1dKernel4Stride2Padding1) {
  // Two input channels, one output channel; weight I x O x k: w[0][0] = [1 10 100 1000],
  // w[1][0] = [2 0 0 0]; x[0] = [1 2 3], x[1] = [1 1 1]; bias -1.
  // L_out = (3 - 1) * 2 - 2 * 1 + 4 = 6; input i adds x[i] * w[t + 1 - 2i] to output t.
  // Channel 0: t=0: w1 = 10; t=1: w2 + 2*w0 = 102; t=2: w3 + 2*w1 = 1020;
  //            t=3: 2*w2 + 3*w0 = 203; t=4: 2*w3 + 3*w1 = 2030; t=5: 3*w2 = 300.
  // Channel 1 only has tap 0: t + 1 - 2i = 0 at t = 1 (i = 1) and t = 3 (i = 2): +2 each.
  DeviceTensor x({1, 2, 3, 1, 1, 1}, {1, 2, 3});
  DeviceTensor w({1, 10, 100, 1000, 2, 0, 0, 0}, {2, 1, 4}), b({-1}, {1});
  DeviceTensor y(std::vector<float>(6), {1, 1, 6});
  Recording rec(device());
  record_conv_transpose1d(rec, x.tensor, w.tensor, b.tensor, y.tensor, {2, 1});
  rec.submit();
  expect_values(y.read(), {9, 103, 1019, 204, 2029, 299});
}

TEST(ConvHand, Linear) {
  // y = x w^T + b: x = [[1 2 3], [4 5 6]], w = [[1 0 -1], [.5 .5 .5]], b = [10 20]:
  // y[0] = [1 - 3 + 10, 3 + 20] = [8 23], y[1] = [4 - 6 + 10, 7.5 + 20] = [8 27.5].
  // Backward with dy = [[1 0], [0 2]]: dx = dy w = [[1 0 -1], [1 1 1]],
  // dw = dy^T x = [[1 2 3], [8 10 12]], db = [1 2].
  DeviceTensor x({1, 2, 3, 4, 5, 6}, {2, 3}), w({1, 0, -1, .5f, .5f, .5f}, {2, 3});
  DeviceTensor b({10, 20}, {2}), y(std::vector<float>(4), {2, 2});
  DeviceTensor dy({1, 0, 0, 2}, {2, 2}), dx(std::vector<float>(6), {2, 3});
  DeviceTensor dw(std::vector<float>(6), {2, 3}), db(std::vector<float>(2), {2});
  Recording rec(device());
  record_linear(rec, x.tensor, w.tensor, b.tensor, y.tensor);
  record_linear_backward_data(rec, dy.tensor, w.tensor, dx.tensor);
  record_linear_backward_weight(rec, x.tensor, dy.tensor, dw.tensor, db.tensor);
  rec.submit();
  expect_values(y.read(), {8, 23, 8, 27.5f});
  expect_values(dx.read(), {1, 0, -1, 1, 1, 1});
  expect_values(dw.read(), {1, 2, 3, 8, 10, 12});
  expect_values(db.read(), {1, 2});
}

TEST(ConvSizes, MatchPyTorch) {
  EXPECT_EQ(conv_output_size(128, 4, 2, 1, 1), 64u);  // audio.c1 time
  EXPECT_EQ(conv_output_size(29, 4, 2, 0, 0), 13u);   // audio.c1 features
  EXPECT_EQ(conv_output_size(32, 4, 1, 1, 2), 32u);   // audio.c3 time
  EXPECT_EQ(conv_output_size(5, 4, 1, 0, 0), 2u);
  EXPECT_EQ(conv_output_size(128, 4, 2, 1, 1), 64u);  // U-Net down
  EXPECT_EQ(conv_output_size(7, 2, 3, 0, 0), 2u);     // floor drops the last input
  EXPECT_EQ(conv_transpose_output_size(64, 4, 2, 1), 128u);
  EXPECT_EQ(conv_transpose_output_size(7, 2, 3, 0), 20u);
  EXPECT_THROW(conv_output_size(2, 4, 1, 0, 1), std::invalid_argument);
  EXPECT_THROW(conv_transpose_output_size(1, 1, 1, 1), std::invalid_argument);
}

TEST(ConvShapes, MismatchesNameTheTensor) {
  DeviceTensor x(std::vector<float>(2 * 3 * 8), {2, 3, 8});
  DeviceTensor w(std::vector<float>(4 * 3 * 3), {4, 3, 3}), b(std::vector<float>(4), {4});
  DeviceTensor y(std::vector<float>(2 * 4 * 8), {2, 4, 8});
  Recording rec(device());
  auto message = [&](auto&& call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Padding 1 keeps T = 8; without it the output would be 6 long.
  EXPECT_EQ(message([&] {
              record_conv1d(rec, x.tensor, w.tensor, b.tensor, y.tensor, {1, 0, 0});
            }),
            "conv1d: y has shape [2, 4, 8], expected [2, 4, 6]");
  EXPECT_EQ(message([&] {
              record_conv1d(rec, x.tensor, w.tensor, b.tensor.view({2, 2}), y.tensor, {1, 1, 1});
            }),
            "conv1d: bias has shape [2, 2], expected [4]");
  EXPECT_EQ(message([&] {
              record_conv1d(rec, x.tensor, w.tensor.view({4, 9}), b.tensor, y.tensor, {1, 1, 1});
            }),
            "conv1d: weight has shape [4, 9], expected rank 3");
  // ConvTranspose1d weights are I x O x k: the O x I x k layout of a conv is refused.
  DeviceTensor wt(std::vector<float>(4 * 3 * 4), {4, 3, 4});
  DeviceTensor yt(std::vector<float>(2 * 3 * 16), {2, 3, 16});
  EXPECT_EQ(message([&] {
              record_conv_transpose1d(rec, x.tensor, wt.tensor, Tensor(), yt.tensor, {2, 1});
            }),
            "conv_transpose1d: weight has shape [4, 3, 4], expected [3, 3, 4]");
  EXPECT_EQ(message([&] { record_linear(rec, x.tensor, w.tensor, b.tensor, y.tensor); }),
            "linear: x has shape [2, 3, 8], expected rank 2");
  // The inference epilogue's BatchNorm has one channel per output channel.
  DeviceTensor three(std::vector<float>(3, 1.0f), {3});
  BatchNormTensors bn{three.tensor, three.tensor, three.tensor, three.tensor};
  EXPECT_EQ(message([&] {
              record_conv1d(rec, x.tensor, w.tensor, b.tensor, y.tensor, {1, 1, 1}, {0.2f, &bn});
            }),
            "conv1d: BatchNorm weight has shape [3], expected [4]");
  // A transposed conv over an input narrower than its taps per stride runs as a GEMM and
  // col2im, which take no epilogue.
  DeviceTensor narrow(std::vector<float>(2 * 4 * 1), {2, 4, 1}),
      wn(std::vector<float>(4 * 3 * 5), {4, 3, 5});
  DeviceTensor yn(std::vector<float>(2 * 3 * 5), {2, 3, 5});
  EXPECT_EQ(message([&] {
              record_conv_transpose1d(rec, narrow.tensor, wn.tensor, Tensor(), yn.tensor, {2, 0},
                                      Epilogue<BatchNormTensors>{});
            }),
            "conv_transpose1d: an input 1 wide, narrower than the kernel's taps per stride, "
            "takes no epilogue");
}

TEST(FastDivisor, MatchesIntegerDivision) {
  for (uint32_t d : {1u, 2u, 3u, 5u, 7u, 13u, 64u, 65u, 127u, 2048u, 12345u, 1u << 31}) {
    FastDivisor f = fast_divisor(d);
    for (uint32_t n : {0u, 1u, d - 1, d, d + 1, 3 * d + 2, 1000003u, 0x7fffffffu, 0xffffffffu})
      EXPECT_EQ(fast_divide(n, f), n / d) << n << " / " << d;
  }
}

// Finite differences: y = op(x, w, b) from the double CPU reference, L = sum lw * y with
// random weights lw, so dL/dy = lw is the dy handed to the GPU backward kernels. Each
// gradient (dx, dw, db) is checked at sampled elements against central differences of L.
enum class Op { Conv2d, Conv1d, ConvTranspose1d, Linear };

struct Problem {
  Op op;
  ConvShape s;
  Conv2dParams conv2d;
  Conv1dParams conv1d;
  ConvTranspose1dParams transpose;
};

std::vector<double> to_double(const std::vector<float>& v) {
  return {v.begin(), v.end()};
}

std::vector<float> random_values(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

std::vector<double> forward(const Problem& p, std::span<const double> x, std::span<const double> w,
                            std::span<const double> b) {
  return p.op == Op::ConvTranspose1d ? reference::conv_transpose<double>(p.s, x, w, b)
                                     : reference::conv<double>(p.s, x, w, b);
}

struct Gradients {
  std::vector<float> dx, dw, db;
};

// Runs the GPU backward passes with dy; dx, dw and db start from `prior` values and
// accumulate (dx only when `accumulate`).
Gradients gpu_backward(const Problem& p, const std::vector<float>& x, const std::vector<float>& w,
                       const std::vector<float>& dy, float prior, bool accumulate) {
  const ConvShape& s = p.s;
  std::vector<uint32_t> xs, ws, ys;
  switch (p.op) {
    case Op::Conv2d:
      xs = {s.n, s.c, s.h, s.w}, ws = {s.o, s.c, s.kh, s.kw}, ys = {s.n, s.o, s.oh, s.ow};
      break;
    case Op::Conv1d:
      xs = {s.n, s.c, s.w}, ws = {s.o, s.c, s.kw}, ys = {s.n, s.o, s.ow};
      break;
    case Op::ConvTranspose1d:
      xs = {s.n, s.c, s.w}, ws = {s.c, s.o, s.kw}, ys = {s.n, s.o, s.ow};
      break;
    case Op::Linear:
      xs = {s.n, s.c}, ws = {s.o, s.c}, ys = {s.n, s.o};
      break;
  }
  DeviceTensor gx(x, xs), gw(w, ws), gdy(dy, ys);
  DeviceTensor gdx(std::vector<float>(x.size(), prior), xs);
  DeviceTensor gdw(std::vector<float>(w.size(), prior), ws),
      gdb(std::vector<float>(s.o, prior), {s.o});
  Recording rec(device());
  switch (p.op) {
    case Op::Conv2d:
      record_conv2d_backward_data(rec, gdy.tensor, gw.tensor, gdx.tensor, p.conv2d, accumulate);
      record_conv2d_backward_weight(rec, gx.tensor, gdy.tensor, gdw.tensor, gdb.tensor, p.conv2d);
      break;
    case Op::Conv1d:
      record_conv1d_backward_data(rec, gdy.tensor, gw.tensor, gdx.tensor, p.conv1d, accumulate);
      record_conv1d_backward_weight(rec, gx.tensor, gdy.tensor, gdw.tensor, gdb.tensor, p.conv1d);
      break;
    case Op::ConvTranspose1d:
      record_conv_transpose1d_backward_data(rec, gdy.tensor, gw.tensor, gdx.tensor, p.transpose,
                                            accumulate);
      record_conv_transpose1d_backward_weight(rec, gx.tensor, gdy.tensor, gdw.tensor, gdb.tensor,
                                              p.transpose);
      break;
    case Op::Linear:
      record_linear_backward_data(rec, gdy.tensor, gw.tensor, gdx.tensor, {}, accumulate);
      record_linear_backward_weight(rec, gx.tensor, gdy.tensor, gdw.tensor, gdb.tensor);
      break;
  }
  rec.submit();
  return {gdx.read(), gdw.read(), gdb.read()};
}

void check_against_finite_differences(const Problem& p) {
  const ConvShape& s = p.s;
  std::vector<float> x = random_values(s.x_size(), 1), w = random_values(s.w_size(), 2);
  std::vector<float> b = random_values(s.o, 3);
  // The loss weights, rounded to float so that the GPU and the loss see the same dy.
  std::vector<float> dy;
  for (double v : testing_support::loss_weights(s.y_size(), 4)) dy.push_back(float(v));
  std::vector<double> lw = to_double(dy), xd = to_double(x), wd = to_double(w), bd = to_double(b);

  Gradients g = gpu_backward(p, x, w, dy, 0.0f, false);
  auto check = [&](const char* name, const std::vector<float>& analytic,
                   const std::function<double(std::span<const double>)>& loss,
                   const std::vector<double>& at) {
    testing_support::GradientCheck r =
        testing_support::check_gradient(loss, at, to_double(analytic), 1e-3);
    EXPECT_GT(r.checked, 0u);
    EXPECT_LT(r.max_rel_error, 1e-4) << name << ": max abs error " << r.max_abs_error;
  };
  check(
      "dx", g.dx,
      [&](std::span<const double> v) {
        return testing_support::weighted_sum(forward(p, v, wd, bd), lw);
      },
      xd);
  check(
      "dw", g.dw,
      [&](std::span<const double> v) {
        return testing_support::weighted_sum(forward(p, xd, v, bd), lw);
      },
      wd);
  check(
      "db", g.db,
      [&](std::span<const double> v) {
        return testing_support::weighted_sum(forward(p, xd, wd, v), lw);
      },
      bd);

  // Accumulation: every gradient lands on top of what its buffer held.
  Gradients acc = gpu_backward(p, x, w, dy, 0.5f, true);
  for (size_t i = 0; i < g.dx.size(); ++i)
    EXPECT_NEAR(acc.dx[i], g.dx[i] + 0.5f, 1e-5) << "dx " << i;
  for (size_t i = 0; i < g.dw.size(); ++i)
    EXPECT_NEAR(acc.dw[i], g.dw[i] + 0.5f, 1e-5) << "dw " << i;
  for (size_t i = 0; i < g.db.size(); ++i)
    EXPECT_NEAR(acc.db[i], g.db[i] + 0.5f, 1e-5) << "db " << i;
}

TEST(ConvGradients, Conv2dAudioC3Padding) {
  Conv2dParams q{1, 1, 1, 2, 0, 0};  // audio.c3: time padded (1, 2)
  check_against_finite_differences(
      {Op::Conv2d, reference::conv2d_shape(3, 5, 9, 5, 7, 4, 4, q), q, {}, {}});
}

TEST(ConvGradients, Conv2dStrideAndAsymmetricPadding) {
  Conv2dParams q{2, 3, 1, 0, 2, 1};
  check_against_finite_differences(
      {Op::Conv2d, reference::conv2d_shape(2, 3, 8, 11, 4, 3, 2, q), q, {}, {}});
}

TEST(ConvGradients, Conv1dStride2) {
  Conv1dParams q{2, 1, 1};  // U-Net down / discriminator blocks
  check_against_finite_differences(
      {Op::Conv1d, reference::conv1d_shape(3, 6, 13, 5, 4, q), {}, q, {}});
}

TEST(ConvGradients, Conv1dKernel3Padding1) {
  Conv1dParams q{1, 1, 1};  // decoders
  check_against_finite_differences(
      {Op::Conv1d, reference::conv1d_shape(2, 7, 9, 3, 3, q), {}, q, {}});
}

TEST(ConvGradients, Conv1dKernel3Padding1ByWinograd) {
  // The decoders' geometry with 16 frames (a multiple of 16), through the Winograd F(4, 3)
  // gradients (the input gradient with flipped weights) on any device.
  Conv1dParams q{1, 1, 1};
  q.kernels.winograd = true;
  check_against_finite_differences(
      {Op::Conv1d, reference::conv1d_shape(2, 7, 16, 3, 3, q), {}, q, {}});
}

TEST(ConvGradients, ConvTranspose1dKernel4Stride2) {
  ConvTranspose1dParams q{2, 1};  // U-Net up
  check_against_finite_differences(
      {Op::ConvTranspose1d, reference::conv_transpose1d_shape(3, 6, 7, 5, 4, q), {}, {}, q});
}

TEST(ConvGradients, ConvTranspose1dStrideAboveKernel) {
  ConvTranspose1dParams q{3, 1};
  check_against_finite_differences(
      {Op::ConvTranspose1d, reference::conv_transpose1d_shape(2, 3, 5, 4, 2, q), {}, {}, q});
}

TEST(ConvGradients, Linear) {
  check_against_finite_differences({Op::Linear, reference::linear_shape(5, 13, 7), {}, {}, {}});
}

}  // namespace
}  // namespace vkg::nn

namespace vkg::nn {
namespace {

// audio.c1's weight gradient (32 x 16 outputs over 16 * 64 * 13 terms) and a three-channel
// bias gradient run as split reductions: several workgroups, partial sums in a scratch
// buffer, a fixed-order final pass (reduce_partials.comp). Replays and fresh recordings give
// the same bits, and the result matches the double-precision reference.
TEST(SplitReductions, WeightAndBiasGradientsAreBitIdenticalRunToRun) {
  const Conv2dParams c1{2, 2, 1, 1, 0, 0};
  const uint32_t n = 16;
  std::vector<float> x(n * 128 * 29), dy(n * 32 * 64 * 13);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  for (float& v : x) v = dist(rng);
  for (float& v : dy) v = dist(rng);
  DeviceTensor gx(x, {n, 1, 128, 29}), gdy(dy, {n, 32, 64, 13});
  auto run = [&](int replays) {
    DeviceTensor dw(std::vector<float>(32 * 16, 0.0f), {32, 1, 4, 4});
    DeviceTensor db(std::vector<float>(32, 0.0f), {32});
    Recording rec(device());
    record_conv2d_backward_weight(rec, gx.tensor, gdy.tensor, dw.tensor, db.tensor, c1);
    // Split: weight gradient + its final sum, and the bias gradient (32 channels: unsplit on
    // a CPU driver, split on a GPU).
    EXPECT_GE(rec.dispatch_count(), 3u);
    for (int i = 0; i < replays; ++i) rec.submit();
    std::vector<float> out = dw.read(), bias = db.read();
    out.insert(out.end(), bias.begin(), bias.end());
    return out;
  };
  std::vector<float> once = run(1), again = run(1), twice = run(2);
  ASSERT_EQ(once.size(), again.size());
  EXPECT_EQ(0, std::memcmp(once.data(), again.data(), once.size() * 4));
  for (size_t i = 0; i < once.size(); ++i) ASSERT_EQ(twice[i], once[i] + once[i]) << i;

  ConvShape s{n, 1, 128, 29, 32, 64, 13, 4, 4, 2, 2, 1, 0};
  std::vector<double> scale;
  std::vector<double> want = reference::conv_backward_weight<float>(s, x, dy, &scale);
  for (size_t i = 0; i < want.size(); ++i)
    ASSERT_NEAR(once[i], want[i], 1e-5 * scale[i] + 1e-7) << "dw element " << i;
}

TEST(SplitReductions, AFewChannelsOverALongTimeSplitTheBiasGradient) {
  const uint32_t n = 3, c = 4, t = 1000, o = 3;
  std::vector<float> x(n * c * t), dy(n * o * t);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  for (float& v : x) v = dist(rng);
  for (float& v : dy) v = dist(rng);
  DeviceTensor gx(x, {n, c, t}), gdy(dy, {n, o, t});
  DeviceTensor dw(std::vector<float>(o * c * 3, 0.0f), {o, c, 3});
  DeviceTensor db(std::vector<float>(o, 0.5f), {o});
  Recording rec(device());
  record_conv1d_backward_weight(rec, gx.tensor, gdy.tensor, dw.tensor, db.tensor, {1, 1, 1});
  EXPECT_EQ(rec.dispatch_count(), 4u);  // both gradients split, each with its final sum
  rec.submit();
  std::vector<float> got = db.read();
  for (uint32_t k = 0; k < o; ++k) {
    double sum = 0.5, magnitude = 0.5;
    for (uint32_t b = 0; b < n; ++b)
      for (uint32_t i = 0; i < t; ++i) {
        sum += dy[(b * o + k) * t + i];
        magnitude += std::abs(dy[(b * o + k) * t + i]);
      }
    EXPECT_NEAR(got[k], sum, 1e-6 * magnitude) << "channel " << k;
  }
}

}  // namespace
}  // namespace vkg::nn
