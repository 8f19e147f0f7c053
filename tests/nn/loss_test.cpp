// Losses: hand-computed values and gradients (weighted and accumulated), gradients against
// finite differences of the CPU reference, bit-identical replays, shape errors.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>

#include "conformance/conformance.h"
#include "conformance/placed.h"
#include "nn/ops/loss.h"
#include "nn/reference/loss.h"
#include "nn/reference/widen.h"
#include "tests/common/finite_difference.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::Placed;
using reference::widen;
using testing_support::device;

// Every hand case runs with weight 2 onto a gradient that already holds 1, so the kernel
// must both scale and accumulate: expected grad = 1 + 2 * dL/dpred.
constexpr float kWeight = 2.0f;

struct Outcome {
  float value;
  std::vector<float> grad;
};

template <typename Record>
Outcome run(const std::vector<float>& pred, const std::vector<uint32_t>& shape,
            const std::vector<float>& target, const std::vector<uint32_t>& target_shape,
            Record record) {
  Placed p(device(), pred, shape), t(device(), target, target_shape),
      g(device(), std::vector<float>(pred.size(), 1.0f), shape),
      v(device(), std::vector<float>{-1.0f}, {1});
  Recording rec(device());
  record(rec, p.tensor(), t.tensor(), v.tensor(), g.tensor());
  rec.submit();
  return {v.read()[0], g.read()};
}

void expect_near(const std::vector<float>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-6) << "element " << i;
}

TEST(Loss, L1OfKnownVectors) {
  // pred - target = [1, -2, 2, -0.5]: mean |.| = 5.5 / 4 = 1.375; dL/dpred = sign / 4.
  Outcome r = run({1, -2, 3, 0.5f}, {4}, {0, 0, 1, 1}, {4},
                  [](auto&&... a) { record_l1_loss(a..., kWeight); });
  EXPECT_NEAR(r.value, 1.375, 1e-6);
  expect_near(r.grad, {1 + 2 * 0.25, 1 - 2 * 0.25, 1 + 2 * 0.25, 1 - 2 * 0.25});
}

TEST(Loss, MseOfKnownVectors) {
  // d = [1, -2, 2, -0.5]: mean d^2 = (1 + 4 + 4 + 0.25) / 4 = 2.3125; dL/dpred = 2d / 4.
  Outcome r = run({1, -2, 3, 0.5f}, {4}, {0, 0, 1, 1}, {4},
                  [](auto&&... a) { record_mse_loss(a..., kWeight); });
  EXPECT_NEAR(r.value, 2.3125, 1e-6);
  expect_near(r.grad, {1 + 2 * 0.5, 1 - 2 * 1.0, 1 + 2 * 1.0, 1 - 2 * 0.25});
}

TEST(Loss, VelocityL1OfKnownSequence) {
  // pred [0, 1, 3], target [0, 2, 2] (N=1, C=1, T=3): velocities [1, 2] and [2, 0],
  // differences [-1, 2], mean |.| over T-1 = 2 steps = 1.5.
  // d/dpred: step 0 (sign -1, / 2) gives pred0 +0.5, pred1 -0.5; step 1 (sign +1, / 2)
  // gives pred1 -0.5, pred2 +0.5 -> [0.5, -1, 0.5].
  Outcome r = run({0, 1, 3}, {1, 1, 3}, {0, 2, 2}, {1, 1, 3},
                  [](auto&&... a) { record_velocity_l1_loss(a..., kWeight); });
  EXPECT_NEAR(r.value, 1.5, 1e-6);
  expect_near(r.grad, {1 + 2 * 0.5, 1 - 2 * 1.0, 1 + 2 * 0.5});
}

TEST(Loss, FirstFrameL1OfKnownSequences) {
  // pred N=2, C=1, T=2: [[1, 9]], [[-1, 9]]; target [[0]], [[1]]: |1 - 0| + |-1 - 1| = 3,
  // mean over N*C = 2 -> 1.5; the gradient touches only t = 0: [0.5, 0, -0.5, 0].
  Outcome r = run({1, 9, -1, 9}, {2, 1, 2}, {0, 1}, {2, 1},
                  [](auto&&... a) { record_first_frame_l1_loss(a..., kWeight); });
  EXPECT_NEAR(r.value, 1.5, 1e-6);
  expect_near(r.grad, {1 + 2 * 0.5, 1, 1 - 2 * 0.5, 1});
}

TEST(Loss, LeastSquaresGanOfKnownScores) {
  // Generator: D(fake) = [0, 2, 0.5]: ((-1)^2 + 1^2 + (-0.5)^2) / 3 = 0.75;
  // dL/dD = 2 (D - 1) / 3 = [-2/3, 2/3, -1/3].
  Placed fake(device(), std::vector<float>{0, 2, 0.5f}, {1, 1, 3}),
      grad_fake(device(), std::vector<float>(3, 1.0f), {1, 1, 3}),
      value(device(), std::vector<float>{-1.0f}, {1});
  Recording g(device());
  record_lsgan_generator_loss(g, fake.tensor(), value.tensor(), grad_fake.tensor(), kWeight);
  g.submit();
  EXPECT_NEAR(value.read()[0], 0.75, 1e-6);
  expect_near(grad_fake.read(), {1 - 2 * 2.0 / 3, 1 + 2 * 2.0 / 3, 1 - 2 * 1.0 / 3});

  // Discriminator: D(real) = [1, 0]: (0 + 1) / 2 = 0.5; D(fake) = [0.5, 0.5, -1]:
  // (0.25 + 0.25 + 1) / 3 = 0.5; halved sum 0.5 * (0.5 + 0.5) = 0.5.
  // dL/dD(real) = 0.5 * 2 (D - 1) / 2 = [0, -0.5]; dL/dD(fake) = 0.5 * 2 D / 3 = [1/6, 1/6, -1/3].
  Placed real(device(), std::vector<float>{1, 0}, {2, 1, 1}),
      grad_real(device(), std::vector<float>(2, 1.0f), {2, 1, 1});
  Placed fake2(device(), std::vector<float>{0.5f, 0.5f, -1}, {1, 1, 3}),
      grad_fake2(device(), std::vector<float>(3, 1.0f), {1, 1, 3});
  Recording d(device());
  record_lsgan_discriminator_loss(d, real.tensor(), fake2.tensor(), value.tensor(),
                                  grad_real.tensor(), grad_fake2.tensor(), kWeight);
  d.submit();
  EXPECT_NEAR(value.read()[0], 0.5, 1e-6);
  expect_near(grad_real.read(), {1, 1 - 2 * 0.5});
  expect_near(grad_fake2.read(), {1 + 2.0 / 6, 1 + 2.0 / 6, 1 - 2.0 / 3});
}

// The GPU gradient (weight 1, zero prior) against central differences of the double
// reference value. Targets keep every L1 difference at least 0.1 from its kink.
enum class Target { Offset, Velocity, FirstFrame };

std::vector<float> make_target(const std::vector<float>& pred, uint32_t t, Target kind) {
  size_t count = kind == Target::FirstFrame ? pred.size() / t : pred.size();
  std::vector<float> step = conformance::random_floats(count, 22, 0.1f, 0.5f);
  std::vector<float> target(count);
  for (size_t i = 0; i < count; ++i) {
    float signed_step = i % 2 ? step[i] : -step[i];
    if (kind == Target::FirstFrame)
      target[i] = pred[i * t] + signed_step;
    else if (kind == Target::Offset || i % t == 0)
      target[i] = pred[i] + signed_step;
    else  // pred's step plus an offset step: velocity differences stay >= 0.1 from 0
      target[i] = target[i - 1] + (pred[i] - pred[i - 1]) + signed_step;
  }
  return target;
}

using Recorder =
    std::function<void(Recording&, const Tensor&, const Tensor&, const Tensor&, const Tensor&)>;
using Value = std::function<double(std::span<const double>, std::span<const double>)>;

void check(const char* name, const std::vector<uint32_t>& shape, Target kind,
           const Recorder& record, const Value& value) {
  uint32_t n = shape[0], c = shape[1], t = shape[2];
  size_t count = size_t(n) * c * t;
  std::vector<float> pred = conformance::random_floats(count, 21, -1.0f, 1.0f);
  std::vector<float> target = make_target(pred, t, kind);
  std::vector<uint32_t> target_shape =
      kind == Target::FirstFrame ? std::vector<uint32_t>{n, c} : shape;
  Placed p(device(), pred, shape), tg(device(), target, target_shape),
      g(device(), std::vector<float>(count), shape), v(device(), std::vector<float>(1), {1});
  Recording rec(device());
  record(rec, p.tensor(), tg.tensor(), v.tensor(), g.tensor());
  rec.submit();
  std::vector<double> td = widen(target);
  auto loss = [&](std::span<const double> x) { return value(x, td); };
  double want = loss(widen(pred));
  auto result = testing_support::check_gradient(loss, widen(pred), widen(g.read()));
  EXPECT_LT(result.max_rel_error, 1e-4) << name;
  EXPECT_NEAR(v.read()[0], want, 1e-6 * std::abs(want)) << name;
  std::printf("%s %s: finite-difference max rel error %.2e (abs %.2e)\n", name,
              conformance::shape_name(shape).c_str(), result.max_rel_error, result.max_abs_error);
}

TEST(Loss, GradientsMatchFiniteDifferences) {
  using S = std::span<const double>;
  const std::vector<uint32_t> shape = {3, 5, 7};
  check(
      "l1", shape, Target::Offset, [](auto&&... a) { record_l1_loss(a...); },
      [](S p, S t) { return reference::l1_loss(p, t).value; });
  check(
      "mse", shape, Target::Offset, [](auto&&... a) { record_mse_loss(a...); },
      [](S p, S t) { return reference::mse_loss(p, t).value; });
  check(
      "velocity_l1", shape, Target::Velocity, [](auto&&... a) { record_velocity_l1_loss(a...); },
      [](S p, S t) { return reference::velocity_l1_loss(p, t, 7).value; });
  check(
      "first_frame_l1", shape, Target::FirstFrame,
      [](auto&&... a) { record_first_frame_l1_loss(a...); },
      [](S p, S t) { return reference::first_frame_l1_loss(p, t, 7).value; });
  check(
      "lsgan_generator", shape, Target::Offset,
      [](Recording& r, const Tensor& p, const Tensor&, const Tensor& v, const Tensor& g) {
        record_lsgan_generator_loss(r, p, v, g);
      },
      [](S p, S) { return reference::lsgan_generator_loss(p).value; });
  // The discriminator with D(real) = pred and D(fake) = the target's values; D(fake)'s
  // gradient goes to a scratch tensor, D(real)'s is checked.
  Placed scratch(device(), std::vector<float>(3 * 5 * 7), shape);
  check(
      "lsgan_discriminator", shape, Target::Offset,
      [&scratch](Recording& r, const Tensor& p, const Tensor& t, const Tensor& v, const Tensor& g) {
        record_lsgan_discriminator_loss(r, p, t, v, g, scratch.tensor());
      },
      [](S p, S t) { return reference::lsgan_discriminator_loss(p, t).value; });
}

TEST(Loss, LossesAccumulateIntoOneZeroedGradientAndReplayBitIdentically) {
  // The training-step pattern: one fill zeroes the gradient, two losses add into it (the
  // recorder orders them), and every replay reproduces the same bits.
  std::vector<uint32_t> shape = {16, 35, 128};
  size_t n = 16 * 35 * 128;
  std::vector<float> pred = conformance::random_floats(n, 31), target(n);
  std::vector<float> step = conformance::random_floats(n, 32, 0.1f, 0.5f);
  for (size_t i = 0; i < n; ++i) target[i] = pred[i] + (i % 3 ? step[i] : -step[i]);
  Placed p(device(), pred, shape), t(device(), target, shape),
      g(device(), std::vector<float>(n, 5.0f), shape), v(device(), std::vector<float>(2), {2});
  Tensor values = v.tensor();
  Recording rec(device());
  rec.fill(*g.tensor().buffer, 0);
  record_l1_loss(rec, p.tensor(), t.tensor(), Tensor(*values.buffer, {1}, values.offset),
                 g.tensor(), 1.0f);
  record_velocity_l1_loss(rec, p.tensor(), t.tensor(),
                          Tensor(*values.buffer, {1}, values.offset + 1), g.tensor(), 0.5f);
  rec.submit();
  std::vector<double> pd = widen(pred), td = widen(target);
  auto l1 = reference::l1_loss(pd, td);
  auto velocity = reference::velocity_l1_loss(pd, td, 128);
  std::vector<float> grad = g.read(), value = v.read();
  EXPECT_NEAR(value[0], l1.value, 1e-6 * l1.value);
  EXPECT_NEAR(value[1], velocity.value, 1e-6 * velocity.value);
  for (size_t i = 0; i < n; ++i)
    ASSERT_NEAR(grad[i], l1.grad[i] + 0.5 * velocity.grad[i], 1e-9) << "element " << i;
  for (int i = 0; i < 3; ++i) {
    rec.submit();
    EXPECT_EQ(v.read(), value);
    EXPECT_EQ(g.read(), grad);
  }
}

TEST(Loss, RejectsMismatchedShapes) {
  Placed a(device(), std::vector<float>(12), {2, 3, 2}),
      b(device(), std::vector<float>(12), {2, 2, 3}), one(device(), std::vector<float>(1), {1}),
      two(device(), std::vector<float>(2), {2}),
      short_seq(device(), std::vector<float>(6), {2, 3, 1});
  Recording rec(device());
  EXPECT_THROW(record_l1_loss(rec, a.tensor(), b.tensor(), one.tensor(), a.tensor()),
               std::invalid_argument);
  EXPECT_THROW(record_mse_loss(rec, a.tensor(), a.tensor(), two.tensor(), a.tensor()),
               std::invalid_argument);
  EXPECT_THROW(record_velocity_l1_loss(rec, short_seq.tensor(), short_seq.tensor(), one.tensor(),
                                       short_seq.tensor()),
               std::invalid_argument);
  EXPECT_THROW(record_first_frame_l1_loss(rec, a.tensor(), a.tensor(), one.tensor(), a.tensor()),
               std::invalid_argument);
  EXPECT_THROW(record_lsgan_generator_loss(rec, a.tensor(), one.tensor(), b.tensor()),
               std::invalid_argument);
}

}  // namespace
}  // namespace vkg::nn

namespace vkg::nn {
namespace {

// A body-sized loss (16 x 35 x 128) runs split: several workgroups, their shares of the
// value in a scratch buffer, a fixed-order final sum. The same bits every run.
TEST(LossSplit, ALargeLossIsSplitAndBitIdenticalRunToRun) {
  const std::vector<uint32_t> shape = {16, 35, 128};
  const uint32_t n = 16 * 35 * 128;
  std::vector<float> pred = conformance::random_floats(n, 1),
                     target = conformance::random_floats(n, 2);
  Placed gp(device(), pred, shape), gt(device(), target, shape, 1);
  auto run = [&] {
    Placed value(device(), std::vector<float>(1, 0.0f), {1}, 2),
        grad(device(), std::vector<float>(n, 0.0f), shape, 4);
    Recording rec(device());
    record_l1_loss(rec, gp.tensor(), gt.tensor(), value.tensor(), grad.tensor());
    EXPECT_EQ(rec.dispatch_count(), 2u);  // the split loss and its final sum
    rec.submit();
    return value.read()[0];
  };
  float first = run(), second = run();
  EXPECT_EQ(std::bit_cast<uint32_t>(first), std::bit_cast<uint32_t>(second));  // bit for bit
  double sum = 0;
  for (uint32_t i = 0; i < n; ++i) sum += std::abs(double(pred[i]) - target[i]);
  EXPECT_NEAR(first, sum / n, 1e-6 * sum / n);
}

}  // namespace
}  // namespace vkg::nn
