// The closed-form joint derivatives against central differences of body::posed_joints, and
// the frame cost's Jacobian against central differences of its residuals.
#include "fitting/joint_jacobian.h"

#include <gtest/gtest.h>

#include <random>

#include "body/random_pose.h"
#include "fitting/keypoint_cost.h"
#include "fitting/synthetic_keypoints.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::fitting {
namespace {

using testing_support::procedural_model;

std::vector<double> joints_at(const body::Model& m, const body::JointSubset& s,
                              const std::vector<double>& coeffs, const double* pose,
                              const double* translation) {
  body::FrameParams<double> p = body::FrameParams<double>::zero(m);
  for (int l = 0; l < m.num_betas; ++l) p.betas[l] = coeffs[l];
  for (int l = 0; l < m.num_expression; ++l) p.expression[l] = coeffs[m.num_betas + l];
  body::set_full_pose(std::span<const double>(pose, body::kFullPose), p);
  for (int c = 0; c < 3; ++c) p.translation[c] = translation[c];
  return body::posed_joints(m, s, p);
}

TEST(JointJacobian, MatchesPosedJointsAndTheirFiniteDifferences) {
  const body::Model& m = procedural_model();
  const body::JointSubset subset = body::joint_subset(m);
  const JointJacobian jac(m);
  const int L = m.num_shape_coefficients();
  auto frames = body::random_frames(m, 2, 99, {0.8, 0.5, 1.5});
  for (const auto& f : frames) {
    std::vector<double> coeffs = f.betas;
    coeffs.insert(coeffs.end(), f.expression.begin(), f.expression.end());
    auto pose = body::to_full_pose(f);
    PosedJoints out;
    jac.evaluate(coeffs.data(), pose.data(), f.translation.data(), true, true, out);
    const auto expected = joints_at(m, subset, coeffs, pose.data(), f.translation.data());
    ASSERT_EQ(out.joints.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(out.joints[i], expected[i], 1e-12);

    const double h = 1e-6;
    double worst = 0, largest = 0;
    for (int q = 0; q < body::kFullPose; ++q) {
      auto up = pose, down = pose;
      up[q] += h;
      down[q] -= h;
      const auto a = joints_at(m, subset, coeffs, up.data(), f.translation.data());
      const auto b = joints_at(m, subset, coeffs, down.data(), f.translation.data());
      for (int r = 0; r < kJointRows; ++r) {
        const double numeric = (a[r] - b[r]) / (2 * h);
        worst = std::max(worst, std::abs(out.d_pose[size_t(r) * body::kFullPose + q] - numeric));
        largest = std::max(largest, std::abs(numeric));
      }
    }
    EXPECT_LT(worst, 1e-7 * largest) << "pose derivatives, largest " << largest;
    worst = largest = 0;
    for (int l = 0; l < L; ++l) {
      auto up = coeffs, down = coeffs;
      up[l] += h;
      down[l] -= h;
      const auto a = joints_at(m, subset, up, pose.data(), f.translation.data());
      const auto b = joints_at(m, subset, down, pose.data(), f.translation.data());
      for (int r = 0; r < kJointRows; ++r) {
        const double numeric = (a[r] - b[r]) / (2 * h);
        worst = std::max(worst, std::abs(out.d_shape[size_t(r) * L + l] - numeric));
        largest = std::max(largest, std::abs(numeric));
      }
    }
    EXPECT_LT(worst, 1e-7 * largest) << "shape derivatives, largest " << largest;
  }
}

TEST(FrameCost, JacobianMatchesFiniteDifferencesOfTheResiduals) {
  const body::Model& m = procedural_model();
  const JointJacobian jac(m);
  const Camera camera{5000, 1080, 1080};
  const body::Motion motion = speaking_motion(m, 1, 3);
  auto keypoints = synthetic_keypoints(m, motion, camera, {.noise_px = 40.0, .seed = 5});
  // Points far off too, so both the quadratic and the flat part of Geman-McClure are checked.
  std::vector<PointTarget> points;
  for (int i = 0; i < kBodyPoints; ++i)
    points.push_back({body::kBody25[i], keypoints[0].body[3 * i] + 150.0 * (i % 3),
                      keypoints[0].body[3 * i + 1], 0.7});
  for (int i = 0; i < kHandPoints; ++i)
    points.push_back({body::kLeftHand21[i], keypoints[0].left_hand[3 * i],
                      keypoints[0].left_hand[3 * i + 1], 0.3});
  for (int i = 0; i < kHandPoints; ++i)
    points.push_back({body::kRightHand21[i], keypoints[0].right_hand[3 * i],
                      keypoints[0].right_hand[3 * i + 1], 0.3});
  for (int i = 17; i < 68; ++i)
    points.push_back({body::openpose_face_to_joint(i), keypoints[0].face[3 * i],
                      keypoints[0].face[3 * i + 1], 0.2});
  std::vector<StillTarget> still = {{62, {0.1, 0.8, 9.0}, 30.0}};
  FrameCost cost(m, jac, camera, points, still);

  FrameVariables v = FrameVariables::zero(m);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  auto blocks = v.blocks();
  const auto sizes = v.block_sizes();
  for (int b = 0; b < kNumBlocks; ++b)
    for (int i = 0; i < sizes[b]; ++i) blocks[b][i] = u(rng);
  v.global_orient[0] += 3.1;
  v.translation[2] = 9.0;

  const int R = cost.num_residuals();
  std::vector<std::vector<double>> J(kNumBlocks);
  std::array<double*, kNumBlocks> jp;
  for (int b = 0; b < kNumBlocks; ++b) {
    J[b].resize(size_t(R) * sizes[b]);
    jp[b] = J[b].data();
  }
  std::vector<double> r(R), up(R), down(R);
  ASSERT_TRUE(cost.Evaluate(blocks.data(), r.data(), jp.data()));
  const double h = 1e-6;
  for (int b = 0; b < kNumBlocks; ++b) {
    double worst = 0, largest = 0;
    for (int i = 0; i < sizes[b]; ++i) {
      const double saved = blocks[b][i];
      blocks[b][i] = saved + h;
      cost.Evaluate(blocks.data(), up.data(), nullptr);
      blocks[b][i] = saved - h;
      cost.Evaluate(blocks.data(), down.data(), nullptr);
      blocks[b][i] = saved;
      for (int k = 0; k < R; ++k) {
        const double numeric = (up[k] - down[k]) / (2 * h);
        worst = std::max(worst, std::abs(J[b][size_t(k) * sizes[b] + i] - numeric));
        largest = std::max(largest, std::abs(numeric));
      }
    }
    EXPECT_GT(largest, 0.0) << "block " << b;
    EXPECT_LT(worst, 1e-6 * largest) << "block " << b << ", largest " << largest;
  }
}

}  // namespace
}  // namespace vkg::fitting
