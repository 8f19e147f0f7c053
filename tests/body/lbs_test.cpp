// The CPU reference LBS against properties that hold exactly, and its Ceres-Jet
// derivatives against finite differences.
#include "body/lbs.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "body/lbs_joints.h"
#include "body/random_pose.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::body {
namespace {

using testing_support::procedural_model;

double distance(const std::vector<double>& v, int a, int b) {
  return std::hypot(v[3 * a] - v[3 * b], v[3 * a + 1] - v[3 * b + 1], v[3 * a + 2] - v[3 * b + 2]);
}

TEST(Lbs, RodriguesIsARotationAndIdentityAtZero) {
  const double r[3] = {0.3, -1.2, 2.9};
  Mat3<double> R = rodrigues(r);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double dot = R[i] * R[j] + R[3 + i] * R[3 + j] + R[6 + i] * R[6 + j];
      EXPECT_NEAR(dot, i == j ? 1.0 : 0.0, 1e-7);  // the 1e-8 epsilon bends it slightly
    }
  // The axis is fixed by the rotation.
  double theta = std::hypot(r[0], r[1], r[2]);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(R[3 * i] * r[0] + R[3 * i + 1] * r[1] + R[3 * i + 2] * r[2], r[i], 1e-7 * theta);
  const double zero[3] = {0, 0, 0};
  Mat3<double> I = rodrigues(zero);
  for (int e = 0; e < 9; ++e) EXPECT_EQ(I[e], e % 4 == 0 ? 1.0 : 0.0);
}

// The stored float32 weights sum to one only to float precision, hence 5e-7 m.
TEST(Lbs, ZeroPoseIsTemplatePlusBlendShapes) {
  const Model& m = procedural_model();
  FrameParams<double> p = FrameParams<double>::zero(m);
  for (int l = 0; l < m.num_betas; ++l) p.betas[l] = 0.5 * (l + 1) - 2;
  for (int l = 0; l < m.num_expression; ++l) p.expression[l] = 1.5 - 0.3 * l;
  std::vector<double> shaped = shaped_vertices<double>(m, p.betas, p.expression);
  Posed<double> posed = lbs(m, p);
  for (size_t i = 0; i < shaped.size(); ++i) ASSERT_NEAR(posed.vertices[i], shaped[i], 5e-7);
  std::vector<Mat3<double>> R(kJoints);
  std::array<double, kFullPose> pose = to_full_pose(p);
  R = joint_rotations<double>(pose);
  for (double f : pose_feature(R)) EXPECT_EQ(f, 0.0);
  std::vector<double> J = regress_joints(m, shaped);
  for (int i = 0; i < 3 * kJoints; ++i) EXPECT_NEAR(posed.joints[i], J[i], 1e-12);
}

TEST(Lbs, OneHotWeightsMoveVerticesRigidly) {
  Model m = procedural_model();
  std::fill(m.posedirs.begin(), m.posedirs.end(), 0.0);
  std::fill(m.weights.begin(), m.weights.end(), 0.0);
  for (int v = 0; v < m.num_vertices; ++v) m.weights[size_t(v) * kJoints + 18] = 1.0;  // l_elbow
  FrameParams<double> p = random_frames(m, 1, 7, {1.5, 0.5, 1.0})[0];
  FrameParams<double> shaped = FrameParams<double>::zero(m);
  shaped.betas = p.betas;
  shaped.expression = p.expression;
  Posed<double> before = lbs(m, shaped), after = lbs(m, p);
  for (int k = 0; k < 200; ++k) {
    int a = (k * 7919) % m.num_vertices, b = (k * 104729 + 13) % m.num_vertices;
    EXPECT_NEAR(distance(after.vertices, a, b), distance(before.vertices, a, b), 1e-7);
  }
}

TEST(Lbs, GlobalOrientationTurnsAboutThePelvis) {
  const Model& m = procedural_model();
  FrameParams<double> p = FrameParams<double>::zero(m);
  p.betas[0] = 1.5;
  p.betas[3] = -1;
  Posed<double> rest = lbs(m, p);
  p.global_orient = {0.4, -2.2, 0.9};
  Posed<double> turned = lbs(m, p);
  Mat3<double> R = rodrigues(p.global_orient.data());
  const double* J0 = rest.joints.data();
  for (int v = 0; v < m.num_vertices; v += 37) {
    const double* x = rest.vertices.data() + 3 * v;
    for (int r = 0; r < 3; ++r) {
      double want = J0[r];
      for (int c = 0; c < 3; ++c) want += R[3 * r + c] * (x[c] - J0[c]);
      ASSERT_NEAR(turned.vertices[3 * v + r], want, 5e-7);
    }
  }
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(turned.joints[r], J0[r], 1e-12);
}

TEST(Lbs, TranslationShiftsVerticesAndAll127Joints) {
  const Model& m = procedural_model();
  FrameParams<double> p = random_frames(m, 1, 11)[0];
  p.translation = {0, 0, 0};
  Posed<double> a = lbs(m, p);
  p.translation = {0.25, -1.5, 3.0};
  Posed<double> b = lbs(m, p);
  for (size_t i = 0; i < a.vertices.size(); ++i)
    ASSERT_NEAR(b.vertices[i] - a.vertices[i], p.translation[i % 3], 1e-12);
  ASSERT_EQ(b.joints.size(), size_t(3 * kAllJoints));
  for (size_t i = 0; i < a.joints.size(); ++i)
    ASSERT_NEAR(b.joints[i] - a.joints[i], p.translation[i % 3], 1e-12);
}

TEST(Lbs, VertexJointsAndLandmarksComeFromThePosedMesh) {
  const Model& m = procedural_model();
  FrameParams<double> p = random_frames(m, 1, 12)[0];
  Posed<double> posed = lbs(m, p);
  for (int k = 0; k < kVertexJoints; ++k)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(posed.joints[3 * (kFirstVertexJoint + k) + c],
                posed.vertices[3 * size_t(kVertexJointIds[k]) + c]);
  for (int k = 0; k < kFaceLandmarks; ++k)
    for (int c = 0; c < 3; ++c) {
      // Landmarks are taken before translation (the weights sum to one only in float).
      double want = p.translation[c];
      for (int q = 0; q < 3; ++q)
        want += m.landmark_bary[3 * k + q] *
                (posed.vertices[3 * size_t(m.faces[3 * size_t(m.landmark_faces[k]) + q]) + c] -
                 p.translation[c]);
      EXPECT_NEAR(posed.joints[3 * (kFirstLandmarkJoint + k) + c], want, 1e-12);
    }
}

// Five parameters, one of them at exactly zero (where Rodrigues relies on its epsilon).
TEST(Lbs, JetDerivativesMatchFiniteDifferences) {
  using Jet = ceres::Jet<double, 5>;
  const Model& m = procedural_model();
  FrameParams<double> base = random_frames(m, 1, 21, {0.8, 0.5, 1.0})[0];
  base.jaw = {0, 0, 0};
  auto slots = [](auto& p) {
    return std::array{&p.body_pose[3 * (18 - 1) + 1], &p.betas[0], &p.expression[0], &p.jaw[0],
                      &p.global_orient[2]};
  };
  FrameParams<Jet> jp;
  jp.betas.resize(base.betas.size());
  jp.expression.resize(base.expression.size());
  auto copy = [](const auto& from, auto& to) {
    for (size_t i = 0; i < from.size(); ++i) to[i] = Jet(from[i]);
  };
  copy(base.betas, jp.betas);
  copy(base.expression, jp.expression);
  copy(base.global_orient, jp.global_orient);
  copy(base.body_pose, jp.body_pose);
  copy(base.jaw, jp.jaw);
  copy(base.left_eye, jp.left_eye);
  copy(base.right_eye, jp.right_eye);
  copy(base.left_hand, jp.left_hand);
  copy(base.right_hand, jp.right_hand);
  copy(base.translation, jp.translation);
  auto jet_slots = slots(jp);
  for (int k = 0; k < 5; ++k) jet_slots[k]->v[k] = 1.0;
  Posed<Jet> posed = lbs(m, jp);

  const int vertices[] = {9120, 5361, 4000, 700, 8846};
  const int joints[] = {20, 22, 60, 90, 120};
  const double h = 1e-6;
  for (int k = 0; k < 5; ++k) {
    FrameParams<double> plus = base, minus = base;
    *slots(plus)[k] += h;
    *slots(minus)[k] -= h;
    Posed<double> a = lbs(m, plus), b = lbs(m, minus);
    for (int v : vertices)
      for (int c = 0; c < 3; ++c) {
        double fd = (a.vertices[3 * v + c] - b.vertices[3 * v + c]) / (2 * h);
        EXPECT_NEAR(posed.vertices[3 * v + c].v[k], fd, 1e-6) << "vertex " << v << " param " << k;
      }
    for (int j : joints)
      for (int c = 0; c < 3; ++c) {
        double fd = (a.joints[3 * j + c] - b.joints[3 * j + c]) / (2 * h);
        EXPECT_NEAR(posed.joints[3 * j + c].v[k], fd, 1e-6) << "joint " << j << " param " << k;
      }
  }
  // The values themselves are the double reference's.
  Posed<double> d = lbs(m, base);
  EXPECT_NEAR(posed.vertices[3 * 9120].a, d.vertices[3 * 9120], 1e-14);
}

}  // namespace
}  // namespace vkg::body

namespace vkg::body {
namespace {

TEST(LbsJoints, MatchTheFullModelAndDifferentiate) {
  const Model& m = testing_support::procedural_model();
  JointSubset subset = joint_subset(m);
  EXPECT_LE(subset.vertices.size(), size_t(kVertexJoints + 3 * kFaceLandmarks));
  for (const auto& p : random_frames(m, 5, 31, {2.0, 1.0, 2.0})) {
    std::vector<double> fast = posed_joints(m, subset, p);
    Posed<double> full = lbs(m, p);
    ASSERT_EQ(fast.size(), full.joints.size());
    for (size_t i = 0; i < fast.size(); ++i) EXPECT_NEAR(fast[i], full.joints[i], 1e-12) << i / 3;
  }
  // One derivative through the Jet path equals the full model's.
  using Jet = ceres::Jet<double, 1>;
  FrameParams<double> base = random_frames(m, 1, 32)[0];
  FrameParams<Jet> jp;
  auto lift = [](const auto& from, auto& to) {
    for (size_t i = 0; i < from.size(); ++i) to[i] = Jet(from[i]);
  };
  jp.betas.resize(base.betas.size());
  jp.expression.resize(base.expression.size());
  lift(base.betas, jp.betas);
  lift(base.expression, jp.expression);
  lift(base.global_orient, jp.global_orient);
  lift(base.body_pose, jp.body_pose);
  lift(base.jaw, jp.jaw);
  lift(base.left_eye, jp.left_eye);
  lift(base.right_eye, jp.right_eye);
  lift(base.left_hand, jp.left_hand);
  lift(base.right_hand, jp.right_hand);
  lift(base.translation, jp.translation);
  jp.body_pose[3 * (16 - 1) + 2].v[0] = 1;  // left shoulder
  std::vector<Jet> fast = posed_joints(m, subset, jp);
  Posed<Jet> full = lbs(m, jp);
  for (int j : {20, 66, 70})
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(fast[3 * j + c].v[0], full.joints[3 * j + c].v[0], 1e-10);
}

}  // namespace
}  // namespace vkg::body
