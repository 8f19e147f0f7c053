// Velocity: hand values, the backward against finite differences of the CPU forward, and
// the GPU backward against the transpose on a known case.
#include <gtest/gtest.h>

#include "conformance/placed.h"
#include "nn/ops/velocity.h"
#include "nn/reference/velocity.h"
#include "tests/common/finite_difference.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::Placed;
using testing_support::device;

TEST(Velocity, HandValues) {
  // Rows (1, 4, 9, 16) and (2, 2, -1, 0): differences from the second frame on, 0 first.
  Placed x(device(), std::vector<float>{1, 4, 9, 16, 2, 2, -1, 0}, {1, 2, 4});
  Placed v(device(), std::vector<float>(8, 5.0f), {1, 2, 4});
  Recording rec(device());
  record_velocity(rec, x.tensor(), v.tensor());
  rec.submit();
  EXPECT_EQ(v.read(), (std::vector<float>{0, 3, 5, 7, 0, 0, -3, 1}));
}

TEST(Velocity, BackwardHandValuesAndAccumulation) {
  // dv = (10, 1, 2, 3): dx[t] = dv[t] (t >= 1) - dv[t + 1] -> (-1, -1, -1, 3); the first
  // frame's velocity is a constant 0, so dv[0] reaches nothing.
  Placed dv(device(), std::vector<float>{10, 1, 2, 3}, {1, 1, 4});
  Placed dx(device(), std::vector<float>{100, 100, 100, 100}, {1, 1, 4});
  Recording write(device()), add(device());
  record_velocity_backward(add, dv.tensor(), dx.tensor(), true);
  add.submit();
  EXPECT_EQ(dx.read(), (std::vector<float>{99, 99, 99, 103}));
  record_velocity_backward(write, dv.tensor(), dx.tensor(), false);
  write.submit();
  EXPECT_EQ(dx.read(), (std::vector<float>{-1, -1, -1, 3}));
}

TEST(Velocity, BackwardMatchesFiniteDifferences) {
  const uint32_t rows = 3, time = 9;
  std::vector<double> x(rows * time);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.7 * double(i));
  std::vector<double> w = testing_support::loss_weights(x.size(), 3);
  auto loss = [&](std::span<const double> in) {
    return testing_support::weighted_sum(reference::velocity(in, time), w);
  };
  std::vector<double> analytic = reference::velocity_backward(w, time);
  auto check = testing_support::check_gradient(loss, x, analytic);
  EXPECT_EQ(check.checked, x.size());
  EXPECT_LT(check.max_rel_error, 1e-8);
}

TEST(Velocity, RejectsMismatchedShapes) {
  Placed x(device(), std::vector<float>(8), {2, 4}), v(device(), std::vector<float>(8), {4, 2});
  Recording rec(device());
  EXPECT_THROW(record_velocity(rec, x.tensor(), v.tensor()), std::invalid_argument);
}

}  // namespace
}  // namespace vkg::nn
