// The fitting priors of ours (fitting/priors.h): the wrist range limit's residual and its
// Jacobian against finite differences, and the lean prior's zero set.
#include "fitting/priors.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>

namespace vkg::fitting {
namespace {

std::array<double, 2> wrist_residuals(const std::array<double, 63>& pose, double* jacobian) {
  std::array<double, 2> r{};
  const double* x[] = {pose.data()};
  double* jacobians[] = {jacobian};
  EXPECT_TRUE(WristLimitPrior().Evaluate(x, r.data(), jacobian ? jacobians : nullptr));
  return r;
}

TEST(WristLimitPrior, NothingWithinTheRangeAndItsJacobianBeyond) {
  std::array<double, 63> pose{};
  pose[57] = 0.5, pose[58] = -0.4, pose[59] = 0.3;  // left wrist (joint 20): 0.71 rad
  pose[60] = 1.1, pose[61] = 0.9, pose[62] = -0.7;  // right wrist (21): 1.58 rad
  std::array<double, 2 * 63> jacobian{};
  const std::array<double, 2> r = wrist_residuals(pose, jacobian.data());
  EXPECT_EQ(r[0], 0.0);
  EXPECT_NEAR(r[1], kWristLimitWeight * (std::sqrt(1.1 * 1.1 + 0.9 * 0.9 + 0.7 * 0.7) - 1.0), 1e-9);
  constexpr double h = 1e-6;
  for (int c = 0; c < 63; ++c) {
    std::array<double, 63> up = pose, down = pose;
    up[size_t(c)] += h;
    down[size_t(c)] -= h;
    const auto ru = wrist_residuals(up, nullptr), rd = wrist_residuals(down, nullptr);
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(jacobian[size_t(i * 63 + c)], (ru[size_t(i)] - rd[size_t(i)]) / (2 * h),
                  1e-5 * kWristLimitWeight)
          << "residual " << i << ", value " << c;
  }
}

double lean_residual(std::array<double, 3> global_orient) {
  double r = 0;
  EXPECT_TRUE(LeanPrior(2.0)(global_orient.data(), &r));
  return r;
}

TEST(LeanPrior, ZeroUprightAtAnyTurnGrowingWithTheLean) {
  const double pi = std::numbers::pi;
  EXPECT_NEAR(lean_residual({pi, 0, 0}), 0.0, 1e-12);  // facing the camera
  EXPECT_NEAR(lean_residual({0, 0, pi}), 0.0, 1e-12);  // turned to face away
  // Facing the camera, tilted by 0.3 rad about the camera's x axis: R_x(pi + 0.3).
  EXPECT_NEAR(std::abs(lean_residual({pi + 0.3, 0, 0})), 2.0 * std::sin(0.3), 1e-12);
  // Rolled in the image plane (about the camera's z), which the keypoints show: no lean.
  const Eigen::AngleAxisd rolled(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pi, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d v = rolled.angle() * rolled.axis();
  EXPECT_NEAR(lean_residual({v.x(), v.y(), v.z()}), 0.0, 1e-12);
}

}  // namespace
}  // namespace vkg::fitting
