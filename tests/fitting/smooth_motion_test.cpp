// Smoothing a fitted motion over time: noise out, slow motion kept, rotations never averaged
// across the quaternion double cover, and nothing done where it cannot apply.
#include "fitting/smooth_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace vkg::fitting {
namespace {

constexpr int kJoints = body::kFullPose / 3;

body::Motion still_motion(int frames) {
  body::Motion m;
  m.frames = frames;
  m.poses.assign(size_t(frames) * body::kFullPose, 0.0);
  m.translation.assign(size_t(frames) * 3, 0.0);
  m.expressions.assign(size_t(frames) * 10, 0.0);
  m.betas.assign(10, 0.5);
  return m;
}

Eigen::Vector3d axis_angle(const body::Motion& m, int t, int joint) {
  const double* p = &m.poses[(size_t(t) * kJoints + joint) * 3];
  return {p[0], p[1], p[2]};
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  auto q = [](const Eigen::Vector3d& v) {
    return v.norm() < 1e-12 ? Eigen::Quaterniond::Identity()
                            : Eigen::Quaterniond(Eigen::AngleAxisd(v.norm(), v.normalized()));
  };
  return q(a).angularDistance(q(b));
}

TEST(SmoothMotion, TakesOutFrameToFrameNoiseAndKeepsTheSlowMotion) {
  const int T = 120;
  body::Motion clean = still_motion(T), noisy = still_motion(T);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int t = 0; t < T; ++t) {
    // An elbow swinging at 0.5 Hz, a translation drifting, an expression following a slow sine.
    const double phase = 2 * M_PI * 0.5 * t / 30.0;
    for (double* p : {&clean.poses[(size_t(t) * kJoints + 18) * 3 + 1],
                      &noisy.poses[(size_t(t) * kJoints + 18) * 3 + 1]})
      *p = 0.8 * std::sin(phase);
    clean.translation[size_t(t) * 3] = noisy.translation[size_t(t) * 3] = 0.01 * t;
    clean.expressions[size_t(t) * 10] = noisy.expressions[size_t(t) * 10] = std::sin(phase);
    for (int k = 0; k < 3; ++k) noisy.poses[(size_t(t) * kJoints + 18) * 3 + k] += noise(rng);
    noisy.translation[size_t(t) * 3 + 1] += noise(rng);
    noisy.expressions[size_t(t) * 10] += noise(rng);
  }
  const body::Motion smooth = smooth_motion(noisy, {});
  ASSERT_EQ(smooth.frames, T);
  double before = 0, after = 0, translation_before = 0, translation_after = 0;
  double expression_before = 0, expression_after = 0;
  for (int t = 0; t < T; ++t) {
    before += angle_between(axis_angle(noisy, t, 18), axis_angle(clean, t, 18));
    after += angle_between(axis_angle(smooth, t, 18), axis_angle(clean, t, 18));
    translation_before += std::abs(noisy.translation[size_t(t) * 3 + 1]);
    translation_after += std::abs(smooth.translation[size_t(t) * 3 + 1]);
    expression_before += std::abs(noisy.expressions[size_t(t) * 10] - clean.expressions[t * 10]);
    expression_after += std::abs(smooth.expressions[size_t(t) * 10] - clean.expressions[t * 10]);
    // A cubic passes a cubic filter unchanged: the linear drift stays exactly.
    EXPECT_NEAR(smooth.translation[size_t(t) * 3], 0.01 * t, 1e-6) << t;
  }
  EXPECT_LT(after, 0.6 * before);
  EXPECT_LT(translation_after, 0.6 * translation_before);
  EXPECT_LT(expression_after, 0.6 * expression_before);
  EXPECT_EQ(smooth.betas, noisy.betas);
}

// A rotation of nearly pi (a camera-facing body's global orientation in OpenCV axes) about an
// axis that turns slowly, written on odd frames the other way round (pi + e about -axis, the
// same rotation): its quaternions alternate between q and about -q. Averaged as they come,
// they would cancel; the rotation must stay what it is.
TEST(SmoothMotion, RotationsNearPiAreNotAveragedAcrossTheDoubleCover) {
  const int T = 40;
  body::Motion m = still_motion(T);
  for (int t = 0; t < T; ++t) {
    const Eigen::Vector3d axis(std::cos(0.02 * t), std::sin(0.02 * t), 0.0);
    const Eigen::Vector3d v =
        t % 2 ? Eigen::Vector3d(-(M_PI + 1e-3) * axis) : Eigen::Vector3d((M_PI - 1e-3) * axis);
    for (int k = 0; k < 3; ++k) m.poses[size_t(t) * body::kFullPose + size_t(k)] = v[k];
  }
  const body::Motion smooth = smooth_motion(m, {});
  for (int t = 0; t < T; ++t)
    EXPECT_LT(angle_between(axis_angle(smooth, t, 0), axis_angle(m, t, 0)), 1e-3) << t;
}

TEST(SmoothMotion, NothingDoneWithoutAWindowOrOnAShortClip) {
  body::Motion m = still_motion(10);
  for (size_t i = 0; i < m.poses.size(); ++i) m.poses[i] = 0.01 * double(i % 7);
  EXPECT_EQ(smooth_motion(m, {.window = 0}).poses, m.poses);
  EXPECT_EQ(smooth_motion(m, {.window = 15}).poses, m.poses);  // 10 frames < 15
}

}  // namespace
}  // namespace vkg::fitting
