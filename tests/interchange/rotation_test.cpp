// Axis-angle to quaternion against SMPL-X's own Rodrigues formula, the hemisphere rule, and
// the Z-X-Y Euler angles BVH stores, poles included.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "body/lbs.h"
#include "interchange/rotation.h"
#include "tests/interchange/matrices.h"

namespace vkg::interchange {
namespace {

using test::product;
Matrix3 rz(double a) {
  return test::rotation_about('Z', a);
}
Matrix3 rx(double a) {
  return test::rotation_about('X', a);
}
Matrix3 ry(double a) {
  return test::rotation_about('Y', a);
}
double max_difference(const Matrix3& a, const Matrix3& b) {
  double d = 0;
  for (size_t i = 0; i < 9; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(Rotation, QuaternionIsTheRodriguesRotation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 200; ++i) {
    // Large, ordinary and tiny rotations (the series branch), and one near a half turn.
    const double scale = i < 50 ? 1.0 : i < 100 ? 0.3 : i < 150 ? 1e-6 : 1.04;
    double r[3] = {scale * u(rng), scale * u(rng), scale * u(rng)};
    const Quaternion q = quaternion_from_axis_angle(r);
    EXPECT_NEAR(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z, 1.0, 1e-15);
    const auto R = body::rodrigues(r);
    Matrix3 expected;
    for (size_t k = 0; k < 9; ++k) expected[k] = R[k];
    // rodrigues adds 1e-8 to each component (for Ceres' derivatives): agreement to ~1e-8.
    EXPECT_LT(max_difference(to_matrix(q), expected), 3e-8) << "rotation " << i;
  }
  const double zero[3] = {0, 0, 0};
  const Quaternion identity = quaternion_from_axis_angle(zero);
  EXPECT_EQ(identity.w, 1.0);
  EXPECT_EQ(identity.x, 0.0);
}

TEST(Rotation, NearestToKeepsTheHemisphere) {
  const Quaternion previous{0.6, 0.8, 0, 0};
  const Quaternion flipped = nearest_to({-0.5, -0.5, 0.5, 0.5}, previous);
  EXPECT_GE(flipped.w * previous.w + flipped.x * previous.x, 0);
  EXPECT_EQ(flipped.w, 0.5);
  EXPECT_EQ(flipped.z, -0.5);
  const Quaternion kept = nearest_to({0.5, 0.5, 0.5, 0.5}, previous);
  EXPECT_EQ(kept.w, 0.5);
}

TEST(Rotation, EulerZxyRebuildsTheMatrix) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 200; ++i) {
    double r[3] = {u(rng), u(rng), u(rng)};
    const Matrix3 R = to_matrix(quaternion_from_axis_angle(r));
    const auto [z, x, y] = euler_zxy(R);
    EXPECT_LE(std::abs(x), std::numbers::pi / 2);
    EXPECT_LT(max_difference(product(product(rz(z), rx(x)), ry(y)), R), 1e-12) << "rotation " << i;
  }
  for (double pole : {std::numbers::pi / 2, -std::numbers::pi / 2}) {
    const Matrix3 R = product(product(rz(0.3), rx(pole)), ry(-0.7));
    const auto [z, x, y] = euler_zxy(R);
    EXPECT_NEAR(x, pole, 1e-7);
    EXPECT_LT(max_difference(product(product(rz(z), rx(x)), ry(y)), R), 1e-7);
  }
}

TEST(Rotation, UnwrapStaysWithinHalfATurn) {
  const double pi = std::numbers::pi;
  EXPECT_NEAR(unwrap_angle(-pi + 0.1, pi - 0.1), pi + 0.1, 1e-12);
  EXPECT_NEAR(unwrap_angle(0.2, 0.1), 0.2, 1e-12);
  EXPECT_NEAR(unwrap_angle(0.2, 4 * pi), 4 * pi + 0.2, 1e-12);
}

}  // namespace
}  // namespace vkg::interchange
