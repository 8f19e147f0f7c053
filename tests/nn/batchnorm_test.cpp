// BatchNorm: a hand-computed batch of four numbers (training and eval), the backward
// kernel against central finite differences of the CPU forward reference (unsplit and with
// split statistics), and bit-identical replays of both paths. The split path's kernels:
// batchnorm_stats.comp, batchnorm_finalize.comp and batchnorm_apply.comp forward,
// batchnorm_backward_sums.comp, reduce_partials.comp and batchnorm_backward_apply.comp
// backward.
#include <gtest/gtest.h>

#include <cmath>

#include "conformance/conformance.h"
#include "conformance/placed.h"
#include "nn/ops/batchnorm.h"
#include "nn/ops/kernel_choices.h"
#include "nn/reference/batchnorm.h"
#include "nn/reference/widen.h"
#include "tests/common/finite_difference.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::Placed;
using conformance::random_floats;
using reference::widen;
using testing_support::device;

// The device tensors of one BatchNorm layer and its gradients.
struct Layer {
  Placed gamma, beta, running_mean, running_var, saved, dgamma, dbeta;
  Layer(std::vector<float> g, std::vector<float> b, std::vector<float> rm, std::vector<float> rv)
      : gamma(device(), g, {uint32_t(g.size())}),
        beta(device(), b, {uint32_t(g.size())}),
        running_mean(device(), rm, {uint32_t(g.size())}),
        running_var(device(), rv, {uint32_t(g.size())}),
        saved(device(), std::vector<float>(2 * g.size()), {uint32_t(2 * g.size())}),
        dgamma(device(), std::vector<float>(g.size()), {uint32_t(g.size())}),
        dbeta(device(), std::vector<float>(g.size()), {uint32_t(g.size())}) {}
  BatchNormTensors tensors() const {
    return {gamma.tensor(), beta.tensor(), running_mean.tensor(), running_var.tensor()};
  }
};

TEST(BatchNorm, FourKnownNumbersInTraining) {
  // x = 1, 2, 3, 4 in one channel (N=1, C=1, T=4), gamma 2, beta 0.5:
  //   mean = 10 / 4 = 2.5
  //   biased var = (1.5^2 + 0.5^2 + 0.5^2 + 1.5^2) / 4 = 5 / 4 = 1.25
  //   invstd = 1 / sqrt(1.25 + 1e-5) = 0.894423...
  //   y = 2 * (x - 2.5) * invstd + 0.5 = -2.18327084, -0.39442361, 1.39442361, 3.18327084
  //   unbiased var = 5 / 3; running_mean = 0.9 * 0 + 0.1 * 2.5 = 0.25,
  //   running_var = 0.9 * 1 + 0.1 * 5/3 = 1.06666667
  Layer bn({2.0f}, {0.5f}, {0.0f}, {1.0f});
  Placed x(device(), std::vector<float>{1, 2, 3, 4}, {1, 1, 4}),
      y(device(), std::vector<float>(4), {1, 1, 4});
  Recording rec(device());
  record_batchnorm_train(rec, x.tensor(), y.tensor(), bn.tensors(), bn.saved.tensor());
  rec.submit();
  std::vector<float> got = y.read();
  const double want[] = {-2.1832708399378538, -0.394423613312618, 1.394423613312618,
                         3.1832708399378538};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], 1e-6) << i;
  EXPECT_NEAR(bn.running_mean.read()[0], 0.25, 1e-7);
  EXPECT_NEAR(bn.running_var.read()[0], 0.9 + 0.1 * 5.0 / 3.0, 1e-7);
  EXPECT_NEAR(bn.saved.read()[0], 2.5, 1e-7);
  EXPECT_NEAR(bn.saved.read()[1], 1.0 / std::sqrt(1.25 + 1e-5), 1e-6);

  // A uniform upstream gradient dy = 1 only shifts y's mean, which normalisation removes:
  //   dbeta = sum dy = 4, dgamma = sum xhat = 0, dx = 0.
  Placed dy(device(), std::vector<float>{1, 1, 1, 1}, {1, 1, 4}),
      dx(device(), std::vector<float>(4, 9.0f), {1, 1, 4});
  Recording back(device());
  record_batchnorm_backward(back, x.tensor(), dy.tensor(), bn.gamma.tensor(), bn.saved.tensor(),
                            dx.tensor(), bn.dgamma.tensor(), bn.dbeta.tensor());
  back.submit();
  for (float v : dx.read()) EXPECT_NEAR(v, 0.0, 1e-6);
  EXPECT_NEAR(bn.dbeta.read()[0], 4.0, 1e-6);
  EXPECT_NEAR(bn.dgamma.read()[0], 0.0, 1e-6);
}

TEST(BatchNorm, FourKnownNumbersInEval) {
  // Running mean 1, running var 3: y = 2 * (x - 1) / sqrt(3 + 1e-5) + 0.5
  //   = 0.5, 1.65469861, 2.80939723, 3.96409584; running stats untouched.
  Layer bn({2.0f}, {0.5f}, {1.0f}, {3.0f});
  Placed x(device(), std::vector<float>{1, 2, 3, 4}, {1, 1, 4}),
      y(device(), std::vector<float>(4), {1, 1, 4});
  Recording rec(device());
  record_batchnorm_eval(rec, x.tensor(), y.tensor(), bn.tensors());
  rec.submit();
  const double want[] = {0.5, 1.6546986138831654, 2.809397227766331, 3.9640958416494962};
  std::vector<float> got = y.read();
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], 1e-6) << i;
  EXPECT_EQ(bn.running_mean.read()[0], 1.0f);
  EXPECT_EQ(bn.running_var.read()[0], 3.0f);
}

// update_running = false (generation on a speech's own statistics): training mode's y and
// saved statistics, and the running statistics as they were, unsplit and split.
TEST(BatchNorm, BatchStatisticsWithoutTheUpdateLeaveTheRunningOnes) {
  for (uint32_t splits : {1u, 3u}) {
    SCOPED_TRACE(std::to_string(splits) + " stretches per channel");
    const KernelChoices kernels{.reduction_splits = splits};
    const std::vector<uint32_t> shape{2, 3, 10};
    const std::vector<float> x_values = random_floats(60, 11, -1.0f, 3.0f);
    Layer updated({1.5f, 0.5f, 1.0f}, {0.1f, -0.2f, 0.3f}, {0.2f, -1.0f, 0.5f}, {1.0f, 2.0f, 0.5f});
    Layer kept({1.5f, 0.5f, 1.0f}, {0.1f, -0.2f, 0.3f}, {0.2f, -1.0f, 0.5f}, {1.0f, 2.0f, 0.5f});
    Placed x(device(), x_values, shape), y_updated(device(), std::vector<float>(60), shape),
        y_kept(device(), std::vector<float>(60), shape);
    Recording rec(device());
    record_batchnorm_train(rec, x.tensor(), y_updated.tensor(), updated.tensors(),
                           updated.saved.tensor(), {.kernels = kernels});
    record_batchnorm_train(rec, x.tensor(), y_kept.tensor(), kept.tensors(), kept.saved.tensor(),
                           {.update_running = false, .kernels = kernels});
    rec.submit();
    EXPECT_EQ(y_kept.read(), y_updated.read());
    EXPECT_EQ(kept.saved.read(), updated.saved.read());
    EXPECT_EQ(kept.running_mean.read(), (std::vector<float>{0.2f, -1.0f, 0.5f}));
    EXPECT_EQ(kept.running_var.read(), (std::vector<float>{1.0f, 2.0f, 0.5f}));
    EXPECT_NE(updated.running_mean.read(), kept.running_mean.read());  // the update happened
  }
}

TEST(BatchNorm, StatisticsOverBatchAndSpatialAxesOfA2dInput) {
  // N=2, C=2, H=1, W=2: channel 0 holds {0, 2} and {4, 6} -> mean 3; channel 1 holds
  // {1, 1} and {1, 1} -> mean 1, var 0, so y = beta there.
  Layer bn({1.0f, 1.0f}, {0.0f, -7.0f}, {0.0f, 0.0f}, {1.0f, 1.0f});
  Placed x(device(), std::vector<float>{0, 2, 1, 1, 4, 6, 1, 1}, {2, 2, 1, 2}),
      y(device(), std::vector<float>(8), {2, 2, 1, 2});
  Recording rec(device());
  record_batchnorm_train(rec, x.tensor(), y.tensor(), bn.tensors(), bn.saved.tensor());
  rec.submit();
  std::vector<float> s = bn.saved.read();
  EXPECT_NEAR(s[0], 3.0, 1e-6);
  EXPECT_NEAR(s[1], 1.0, 1e-6);
  EXPECT_NEAR(s[2], 1.0 / std::sqrt(5.0 + 1e-5), 1e-6);  // var (9 + 1 + 1 + 9) / 4 = 5
  std::vector<float> got = y.read();
  EXPECT_NEAR(got[2], -7.0, 1e-6);
  EXPECT_NEAR(got[7], -7.0, 1e-6);
}

// The GPU backward (dx, dgamma, dbeta for dy = w) against central differences of the
// double reference forward on L = sum w * y; the reference backward is checked too.
void check_backward(const std::vector<uint32_t>& shape, const KernelChoices& kernels = {}) {
  reference::BatchNormShape s{shape[0], shape[1], 1};
  for (size_t i = 2; i < shape.size(); ++i) s.spatial *= shape[i];
  uint32_t c = s.channels;
  std::vector<float> x = random_floats(s.size(), 3, -1.0f, 2.0f);
  std::vector<float> gamma = random_floats(c, 4, 0.5f, 1.5f), beta = random_floats(c, 5);
  std::vector<double> w = testing_support::loss_weights(s.size(), 6);
  std::vector<float> wf(w.begin(), w.end());
  std::vector<double> wd(wf.begin(), wf.end());  // the float weights the GPU sees

  Layer bn(gamma, beta, std::vector<float>(c, 0.0f), std::vector<float>(c, 1.0f));
  Placed gx(device(), x, shape), gy(device(), std::vector<float>(s.size()), shape),
      gdy(device(), wf, shape), gdx(device(), std::vector<float>(s.size()), shape);
  Recording rec(device());
  record_batchnorm_train(rec, gx.tensor(), gy.tensor(), bn.tensors(), bn.saved.tensor(),
                         {.kernels = kernels});
  record_batchnorm_backward(rec, gx.tensor(), gdy.tensor(), bn.gamma.tensor(), bn.saved.tensor(),
                            gdx.tensor(), bn.dgamma.tensor(), bn.dbeta.tensor(), false, kernels);
  rec.submit();

  std::vector<double> xd = widen(x), gd = widen(gamma), bd = widen(beta);
  std::vector<double> zeros(c, 0.0), ones(c, 1.0);
  auto loss = [&](std::span<const double> xs, std::span<const double> gs,
                  std::span<const double> bs) {
    return testing_support::weighted_sum(reference::batchnorm_train(xs, s, gs, bs, zeros, ones).y,
                                         wd);
  };
  auto gpu_dx = widen(gdx.read()), gpu_dgamma = widen(bn.dgamma.read()),
       gpu_dbeta = widen(bn.dbeta.read());
  auto fx = [&](std::span<const double> v) { return loss(v, gd, bd); };
  auto fg = [&](std::span<const double> v) { return loss(xd, v, bd); };
  auto fb = [&](std::span<const double> v) { return loss(xd, gd, v); };
  auto ref = reference::batchnorm_backward(xd, wd, s, gd);

  auto dx = testing_support::check_gradient(fx, xd, gpu_dx);
  auto dg = testing_support::check_gradient(fg, gd, gpu_dgamma);
  auto db = testing_support::check_gradient(fb, bd, gpu_dbeta);
  EXPECT_LT(dx.max_rel_error, 1e-3) << "dx, abs " << dx.max_abs_error;
  EXPECT_LT(dg.max_rel_error, 1e-3) << "dgamma, abs " << dg.max_abs_error;
  EXPECT_LT(db.max_rel_error, 1e-3) << "dbeta, abs " << db.max_abs_error;
  EXPECT_LT(testing_support::check_gradient(fx, xd, ref.dx).max_rel_error, 1e-6);
  EXPECT_LT(testing_support::check_gradient(fg, gd, ref.dgamma).max_rel_error, 1e-6);
  EXPECT_LT(testing_support::check_gradient(fb, bd, ref.dbeta).max_rel_error, 1e-6);
  std::printf("batchnorm %s: finite-difference max rel error dx %.2e, dgamma %.2e, dbeta %.2e\n",
              conformance::shape_name(shape).c_str(), dx.max_rel_error, dg.max_rel_error,
              db.max_rel_error);
}

TEST(BatchNorm, BackwardMatchesFiniteDifferences1d) {
  check_backward({3, 4, 5});
}
TEST(BatchNorm, BackwardMatchesFiniteDifferences2d) {
  check_backward({2, 3, 2, 3});
}
TEST(BatchNorm, BackwardMatchesFiniteDifferencesBatchOfTwoValues) {
  check_backward({1, 2, 2});
}

TEST(BatchNorm, BackwardWithSplitStatisticsMatchesFiniteDifferences) {
  // Seven stretches of 8 or 9 values per channel for 3 x 4 x 20, one value each for 1 x 2 x 2.
  const KernelChoices seven{.reduction_splits = 7};
  check_backward({3, 4, 20}, seven);
  check_backward({1, 2, 2}, seven);
}

// One training step (forward and backward) of a layer, with its outputs and the recording's
// dispatch count.
struct Step {
  std::vector<float> y, saved, running_mean, running_var, dx, dgamma, dbeta;
  size_t dispatches = 0;
  bool operator==(const Step&) const = default;
};

Step run_step(const std::vector<uint32_t>& shape, const KernelChoices& kernels = {},
              uint32_t replays = 1) {
  uint32_t c = shape[1];
  size_t n = 1;
  for (uint32_t d : shape) n *= d;
  Layer bn(random_floats(c, 1, 0.5f, 1.5f), random_floats(c, 2), random_floats(c, 3),
           random_floats(c, 4, 0.5f, 2.0f));
  Placed x(device(), random_floats(n, 5, -1.0f, 3.0f), shape),
      y(device(), std::vector<float>(n), shape), dy(device(), random_floats(n, 6), shape),
      dx(device(), std::vector<float>(n), shape);
  Recording rec(device());
  record_batchnorm_train(rec, x.tensor(), y.tensor(), bn.tensors(), bn.saved.tensor(),
                         {.kernels = kernels});
  record_batchnorm_backward(rec, x.tensor(), dy.tensor(), bn.gamma.tensor(), bn.saved.tensor(),
                            dx.tensor(), bn.dgamma.tensor(), bn.dbeta.tensor(), false, kernels);
  for (uint32_t i = 0; i < replays; ++i) rec.submit();
  return {y.read(),  bn.saved.read(),  bn.running_mean.read(), bn.running_var.read(),
          dx.read(), bn.dgamma.read(), bn.dbeta.read(),        rec.dispatch_count()};
}

void expect_close(const std::vector<float>& got, const std::vector<float>& want, double rel,
                  const char* name) {
  ASSERT_EQ(got.size(), want.size()) << name;
  double scale = 0;
  for (float v : want) scale = std::max(scale, double(std::abs(v)));
  for (size_t i = 0; i < got.size(); ++i)
    ASSERT_NEAR(got[i], want[i], rel * scale) << name << "[" << i << "]";
}

TEST(BatchNorm, SplitStatisticsAgreeWithOneWorkgroupPerChannelAndReplayBitIdentically) {
  // One channel of 4 x 3000 values: on a GPU it splits into stretches by itself (a CPU
  // driver keeps one workgroup per channel); forcing 1 gives the one-workgroup-per-channel
  // kernels, 5 an uneven split on any device.
  std::vector<uint32_t> shape = {4, 1, 3000};
  const KernelChoices one{.reduction_splits = 1}, split{.reduction_splits = 5};
  Step unsplit = run_step(shape, one), natural = run_step(shape), five = run_step(shape, split);
  EXPECT_EQ(five, run_step(shape, split)) << "a split step must give the same bits every run";
  Step replayed = run_step(shape, split, 2);
  EXPECT_EQ(replayed.saved, five.saved) << "a replay must give the same bits";
  EXPECT_EQ(unsplit.dispatches, 2u);
  EXPECT_EQ(five.dispatches, 6u);  // stats, finalize, apply; sums, reduce, apply
  if (device().info().type != VK_PHYSICAL_DEVICE_TYPE_CPU) {
    EXPECT_GT(natural.dispatches, 2u);
  } else {
    EXPECT_EQ(natural.dispatches, 2u);
  }
  for (const Step* split : {&natural, &five}) {
    expect_close(split->y, unsplit.y, 1e-5, "y");
    expect_close(split->saved, unsplit.saved, 1e-5, "saved");
    expect_close(split->running_mean, unsplit.running_mean, 1e-5, "running_mean");
    expect_close(split->running_var, unsplit.running_var, 1e-5, "running_var");
    expect_close(split->dx, unsplit.dx, 1e-5, "dx");
    expect_close(split->dgamma, unsplit.dgamma, 1e-5, "dgamma");
    expect_close(split->dbeta, unsplit.dbeta, 1e-5, "dbeta");
  }
}

TEST(BatchNorm, ReplaysAreBitIdentical) {
  // Fixed-order reductions: the same inputs give the same bits on every replay.
  std::vector<uint32_t> shape = {3, 5, 257};
  size_t n = 3 * 5 * 257;
  Layer bn(std::vector<float>(5, 1.0f), std::vector<float>(5, 0.0f), std::vector<float>(5, 0.0f),
           std::vector<float>(5, 1.0f));
  Placed x(device(), random_floats(n, 8), shape), y(device(), std::vector<float>(n), shape),
      dy(device(), random_floats(n, 9), shape), dx(device(), std::vector<float>(n), shape);
  Recording rec(device());
  rec.fill(*bn.dgamma.tensor().buffer, 0);
  rec.fill(*bn.dbeta.tensor().buffer, 0);
  record_batchnorm_train(rec, x.tensor(), y.tensor(), bn.tensors(), bn.saved.tensor());
  record_batchnorm_backward(rec, x.tensor(), dy.tensor(), bn.gamma.tensor(), bn.saved.tensor(),
                            dx.tensor(), bn.dgamma.tensor(), bn.dbeta.tensor());
  rec.submit();
  auto first = std::make_tuple(bn.saved.read(), dx.read(), bn.dgamma.read(), bn.dbeta.read());
  rec.submit();
  EXPECT_EQ(first, std::make_tuple(bn.saved.read(), dx.read(), bn.dgamma.read(), bn.dbeta.read()));
}

TEST(BatchNorm, RejectsMismatchedShapes) {
  Layer bn({1, 1, 1}, {0, 0, 0}, {0, 0, 0}, {1, 1, 1});
  Placed x(device(), std::vector<float>(24), {2, 3, 4}),
      y(device(), std::vector<float>(24), {2, 4, 3}), flat(device(), std::vector<float>(24), {24});
  Recording rec(device());
  EXPECT_THROW(record_batchnorm_train(rec, x.tensor(), y.tensor(), bn.tensors(), bn.saved.tensor()),
               std::invalid_argument);
  EXPECT_THROW(record_batchnorm_eval(rec, flat.tensor(), flat.tensor(), bn.tensors()),
               std::invalid_argument);
  Layer wrong({1, 1}, {0, 0}, {0, 0}, {1, 1});
  EXPECT_THROW(record_batchnorm_eval(rec, x.tensor(), x.tensor(), wrong.tensors()),
               std::invalid_argument);
}

}  // namespace
}  // namespace vkg::nn
