// Linear interpolation along time: hand-computed up- and downsampling, the backward kernel
// against finite differences of the CPU forward, and shape errors.
#include <gtest/gtest.h>

#include "conformance/conformance.h"
#include "conformance/placed.h"
#include "nn/ops/interp.h"
#include "nn/reference/interp.h"
#include "nn/reference/widen.h"
#include "tests/common/finite_difference.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::Placed;
using reference::widen;
using testing_support::device;

std::vector<float> interpolate(const std::vector<float>& x, uint32_t n_out) {
  uint32_t n_in = uint32_t(x.size());
  Placed gx(device(), x, {1, 1, n_in}), gy(device(), std::vector<float>(n_out), {1, 1, n_out});
  Recording rec(device());
  record_interpolate_linear(rec, gx.tensor(), gy.tensor());
  rec.submit();
  return gy.read();
}

std::vector<float> interpolate_backward(const std::vector<float>& dy, uint32_t n_in) {
  uint32_t n_out = uint32_t(dy.size());
  Placed gdy(device(), dy, {1, 1, n_out}), gdx(device(), std::vector<float>(n_in), {1, 1, n_in});
  Recording rec(device());
  record_interpolate_linear_backward(rec, gdy.tensor(), gdx.tensor());
  rec.submit();
  return gdx.read();
}

TEST(Interpolate, TwoToFour) {
  // x = [1, 3], T_in / T_out = 0.5, s(t) = max((t + 0.5) * 0.5 - 0.5, 0):
  //   t=0: s = -0.25 -> 0      y = 1
  //   t=1: s = 0.25            y = 0.75 * 1 + 0.25 * 3 = 1.5
  //   t=2: s = 0.75            y = 0.25 * 1 + 0.75 * 3 = 2.5
  //   t=3: s = 1.25, i0 = 1, i1 = min(2, 1) = 1: y = 3
  EXPECT_EQ(interpolate({1, 3}, 4), (std::vector<float>{1, 1.5f, 2.5f, 3}));
  // Backward of dy = [1, 2, 3, 4] through the same weights:
  //   dx0 = 1 + 0.75 * 2 + 0.25 * 3 = 3.25;  dx1 = 0.25 * 2 + 0.75 * 3 + 4 = 6.75
  EXPECT_EQ(interpolate_backward({1, 2, 3, 4}, 2), (std::vector<float>{3.25f, 6.75f}));
}

TEST(Interpolate, FourToTwo) {
  // x = [1, 2, 3, 4], scale 2: t=0: s = 0.5 -> 1.5;  t=1: s = 2.5 -> 3.5.
  EXPECT_EQ(interpolate({1, 2, 3, 4}, 2), (std::vector<float>{1.5f, 3.5f}));
  // dy = [1, 10]: dx = [0.5, 0.5, 5, 5].
  EXPECT_EQ(interpolate_backward({1, 10}, 4), (std::vector<float>{0.5f, 0.5f, 5, 5}));
}

TEST(Interpolate, EqualLengthsAreTheIdentity) {
  // T_in = T_out: s(t) = (t + 0.5) - 0.5 = t exactly, lambda = 0.
  EXPECT_EQ(interpolate({4, -1, 2.5f}, 3), (std::vector<float>{4, -1, 2.5f}));
  EXPECT_EQ(interpolate_backward({4, -1, 2.5f}, 3), (std::vector<float>{4, -1, 2.5f}));
}

TEST(Interpolate, OneSampleBroadcastsAndManyCollapse) {
  EXPECT_EQ(interpolate({7}, 3), (std::vector<float>{7, 7, 7}));
  // 3 -> 1: s = 0.5 * 3 - 0.5 = 1, the middle sample.
  EXPECT_EQ(interpolate({1, 5, 9}, 1), (std::vector<float>{5}));
  EXPECT_EQ(interpolate_backward({2, 3, 4}, 1), (std::vector<float>{9}));
}

// Linear in x, so the check is exact up to rounding: the GPU gather against central
// differences of the double reference forward on a random weighted sum.
void check_backward(uint32_t rows, uint32_t n_in, uint32_t n_out) {
  std::vector<float> wf = conformance::random_floats(size_t(rows) * n_out, n_in + n_out);
  std::vector<double> w = widen(wf);
  Placed gdy(device(), wf, {1, rows, n_out}),
      gdx(device(), std::vector<float>(size_t(rows) * n_in), {1, rows, n_in});
  Recording rec(device());
  record_interpolate_linear_backward(rec, gdy.tensor(), gdx.tensor());
  rec.submit();
  std::vector<double> x = widen(conformance::random_floats(size_t(rows) * n_in, 2));
  auto loss = [&](std::span<const double> v) {
    return testing_support::weighted_sum(reference::interpolate_linear(v, rows, n_in, n_out), w);
  };
  auto check = testing_support::check_gradient(loss, x, widen(gdx.read()), 1e-3, 64);
  EXPECT_LT(check.max_rel_error, 1e-4) << n_in << " -> " << n_out;
  std::printf("interpolate %u -> %u: finite-difference max rel error %.2e (abs %.2e)\n", n_in,
              n_out, check.max_rel_error, check.max_abs_error);
}

TEST(Interpolate, BackwardMatchesFiniteDifferences) {
  check_backward(3, 64, 128);
  check_backward(2, 7, 3);
  check_backward(2, 13, 65);
  check_backward(1, 128, 7);
}

TEST(Interpolate, RejectsMismatchedShapes) {
  Placed a(device(), std::vector<float>(12), {2, 3, 2}),
      b(device(), std::vector<float>(12), {3, 2, 2}), flat(device(), std::vector<float>(12), {12});
  Recording rec(device());
  EXPECT_THROW(record_interpolate_linear(rec, a.tensor(), b.tensor()), std::invalid_argument);
  EXPECT_THROW(record_interpolate_linear(rec, flat.tensor(), a.tensor()), std::invalid_argument);
  EXPECT_THROW(record_interpolate_linear_backward(rec, a.tensor(), flat.tensor()),
               std::invalid_argument);
}

}  // namespace
}  // namespace vkg::nn
