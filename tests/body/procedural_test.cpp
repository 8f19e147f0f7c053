// The procedural model has the SMPL-X layout and puts things where SMPL-X has them.
#include "body/procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>

#include "body/joint_map.h"
#include "body/lbs.h"
#include "io/npz.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::body {
namespace {

using testing_support::procedural_model;

std::array<double, 3> vertex(const Model& m, int v) {
  return {m.v_template[3 * v], m.v_template[3 * v + 1], m.v_template[3 * v + 2]};
}

TEST(Procedural, HasTheSmplxLayout) {
  const Model& m = procedural_model();
  EXPECT_EQ(m.num_vertices, 10475);
  EXPECT_EQ(m.num_faces(), 2 * 10475 - 4 * 23);
  for (int j = 0; j < kJoints; ++j) EXPECT_EQ(m.parents[j], kSmplxParents[j]);
  EXPECT_EQ(m.num_landmarks(), 51);
}

// Every key the file holds, with the dtype and shape of the official SMPL-X layout
// (docs/references.md "SMPL-X .npz"), so that the public smplx loader reads it.
TEST(Procedural, WritesEveryKeyWithTheOfficialDtypeAndShape) {
  struct Expected {
    std::string dtype;
    std::vector<size_t> shape;
  };
  const size_t F = 2 * 10475 - 4 * 23;
  const std::map<std::string, Expected> layout = {
      {"v_template", {"<f4", {10475, 3}}},
      {"f", {"<u4", {F, 3}}},
      {"shapedirs", {"<f4", {10475, 3, 20}}},
      {"posedirs", {"<f4", {10475, 3, 486}}},
      {"J_regressor", {"<f4", {55, 10475}}},
      {"weights", {"<f4", {10475, 55}}},
      {"kintree_table", {"<u4", {2, 55}}},
      {"hands_componentsl", {"<f4", {45, 45}}},
      {"hands_componentsr", {"<f4", {45, 45}}},
      {"hands_meanl", {"<f4", {45}}},
      {"hands_meanr", {"<f4", {45}}},
      {"lmk_faces_idx", {"<i8", {51}}},
      {"lmk_bary_coords", {"<f4", {51, 3}}},
      {"dynamic_lmk_faces_idx", {"<i8", {79, 17}}},
      {"dynamic_lmk_bary_coords", {"<f4", {79, 17, 3}}},
  };
  io::NpzReader npz(testing_support::procedural_model_file());
  EXPECT_EQ(npz.keys().size(), layout.size());
  for (const auto& key : npz.keys()) {
    ASSERT_TRUE(layout.contains(key)) << "unexpected key " << key;
    io::NpyHeader header = npz.header(key);
    EXPECT_EQ(header.dtype, layout.at(key).dtype) << key;
    EXPECT_EQ(header.shape, layout.at(key).shape) << key;
    EXPECT_FALSE(header.fortran_order) << key;
  }
}

// For every head turn, 17 contour points on the head with convex weights, running from the
// subject's right over the chin to the left, and moving as the head turns.
TEST(Procedural, FaceContourTableLiesOnTheHead) {
  const Model& m = procedural_model();
  ASSERT_EQ(m.contour_faces.size(), 79u * 17);
  ASSERT_EQ(m.contour_bary.size(), 79u * 17 * 3);
  auto point = [&](int turn, int k) {
    std::array<double, 3> p{};
    size_t i = size_t(turn) * 17 + k;
    for (int q = 0; q < 3; ++q)
      for (int c = 0; c < 3; ++c)
        p[c] += m.contour_bary[3 * i + q] *
                m.v_template[3 * size_t(m.faces[3 * size_t(m.contour_faces[i]) + q]) + c];
    return p;
  };
  for (size_t i = 0; i < m.contour_faces.size(); ++i) {
    double w = 0;
    for (int q = 0; q < 3; ++q) {
      EXPECT_GE(m.contour_bary[3 * i + q], 0.0);
      w += m.contour_bary[3 * i + q];
    }
    EXPECT_NEAR(w, 1.0, 1e-6);
  }
  for (int turn : {0, 20, 39, 40, 60, 78}) {
    EXPECT_LT(point(turn, 0)[0], point(turn, 16)[0]) << turn;  // right (-x) first
    EXPECT_LT(point(turn, 8)[1], point(turn, 0)[1]) << turn;   // the chin is lowest
  }
  // Turned one way and the other, the same contour point sits on different triangles.
  EXPECT_NE(m.contour_faces[20 * 17 + 2], m.contour_faces[59 * 17 + 2]);
}

TEST(Procedural, RegressorReproducesTheRestJoints) {
  const Model& m = procedural_model();
  std::vector<double> J = regress_joints(m, m.v_template);
  std::vector<double> rest = procedural_rest_joints();
  for (int i = 0; i < 3 * kJoints; ++i) EXPECT_NEAR(J[i], rest[i], 2e-6) << i / 3;
}

// Local, so that shape changes move each joint with the flesh around it.
TEST(Procedural, EachJointIsRegressedFromVerticesNearIt) {
  const Model& m = procedural_model();
  std::vector<double> rest = procedural_rest_joints();
  for (int j = 0; j < kJoints; ++j) {
    int used = 0;
    for (int v = 0; v < m.num_vertices; ++v) {
      if (m.j_regressor[size_t(j) * m.num_vertices + v] == 0) continue;
      ++used;
      auto p = vertex(m, v);
      double d = std::hypot(p[0] - rest[3 * j], p[1] - rest[3 * j + 1], p[2] - rest[3 * j + 2]);
      ASSERT_LT(d, 0.2) << kSmplxJointNames[j] << " uses vertex " << v;
      if (std::abs(rest[3 * j]) > 0.03) {  // a thigh reaches just past the midline
        ASSERT_GT(p[0] * (rest[3 * j] > 0 ? 1 : -1), -0.02)
            << kSmplxJointNames[j] << " uses the other side";
      }
    }
    EXPECT_GE(used, 16) << kSmplxJointNames[j];
  }
}

TEST(Procedural, WeightsAreSmoothPartitionsOfUnity) {
  const Model& m = procedural_model();
  for (int v = 0; v < m.num_vertices; ++v) {
    double sum = 0;
    int nonzero = 0;
    for (int j = 0; j < kJoints; ++j) {
      double w = m.weights[size_t(v) * kJoints + j];
      ASSERT_GE(w, 0.0);
      sum += w;
      nonzero += w != 0;
    }
    ASSERT_NEAR(sum, 1.0, 1e-6) << v;
    ASSERT_LE(nonzero, 4) << v;
  }
}

TEST(Procedural, VertexJointsSitAtTheirAnatomicalPlaces) {
  const Model& m = procedural_model();
  std::vector<double> J = procedural_rest_joints();
  auto at = [&](int k) { return vertex(m, kVertexJointIds[k]); };
  // Nose: the front-most point of the head, on the midline.
  auto nose = at(0);
  EXPECT_NEAR(nose[0], 0, 0.01);
  for (int v = 0; v < m.num_vertices; ++v)
    if (m.v_template[3 * v + 1] > 0.25) {
      ASSERT_LE(m.v_template[3 * v + 2], nose[2]);
    }
  // Eyes in front of the eye joints, right eye at -x; ears at the sides of the head.
  for (int k : {1, 2}) {
    int joint = k == 1 ? 24 : 23;
    EXPECT_NEAR(at(k)[0], J[3 * joint], 1e-6);
    EXPECT_GT(at(k)[2], J[3 * joint + 2]);
  }
  EXPECT_LT(at(3)[0], -0.08);
  EXPECT_GT(at(4)[0], 0.08);
  EXPECT_NEAR(at(3)[1], J[3 * 23 + 1], 0.03);
  // Toes at the front of the feet, on the floor; heels at the back. Big toe inside of the
  // small toe.
  for (int side : {0, 1}) {
    double sx = side == 0 ? 1 : -1;
    auto big = at(5 + 3 * side), small = at(6 + 3 * side), heel = at(7 + 3 * side);
    EXPECT_GT(big[2], 0.12);
    EXPECT_GT(small[2], 0.08);
    EXPECT_LT(heel[2], -0.06);
    for (auto p : {big, small, heel}) EXPECT_LT(p[1], -1.27);
    EXPECT_LT(sx * big[0], sx * small[0]);
  }
  // Fingertips beyond the last joint of their finger (thumb, index, middle, ring, pinky).
  const int last_joint[5] = {39, 27, 30, 36, 33};
  for (int side : {0, 1})
    for (int k = 0; k < 5; ++k) {
      int j = last_joint[k] + 15 * side, parent = j - 1;
      auto tip = at(11 + 5 * side + k);
      double dir[3], along = 0, length = 0;
      for (int c = 0; c < 3; ++c) {
        dir[c] = J[3 * j + c] - J[3 * parent + c];
        length += dir[c] * dir[c];
      }
      for (int c = 0; c < 3; ++c) along += (tip[c] - J[3 * j + c]) * dir[c] / std::sqrt(length);
      EXPECT_GT(along, 0.01) << "fingertip " << k << " side " << side;
    }
}

TEST(Procedural, LandmarksAreOnTheFace) {
  const Model& m = procedural_model();
  Posed<double> rest = lbs(m, FrameParams<double>::zero(m));
  for (int k = 0; k < kFaceLandmarks; ++k) {
    const double* p = rest.joints.data() + 3 * (kFirstLandmarkJoint + k);
    EXPECT_LT(std::abs(p[0]), 0.06) << k;
    EXPECT_GT(p[1], 0.32) << k;
    EXPECT_LT(p[1], 0.43) << k;
    EXPECT_GT(p[2], 0.06) << k;  // the front of the head is at z = 0.10
    double w = 0;
    for (int q = 0; q < 3; ++q) {
      EXPECT_GE(m.landmark_bary[3 * k + q], 0.0);
      w += m.landmark_bary[3 * k + q];
    }
    EXPECT_NEAR(w, 1.0, 1e-6);
  }
  // Image order: right brow (-x) before left, mouth corners at the ends of the outer lip.
  EXPECT_LT(rest.joints[3 * 76], rest.joints[3 * 81]);
  EXPECT_LT(rest.joints[3 * (76 + 31)], rest.joints[3 * (76 + 37)]);
}

TEST(Procedural, HandBasesAreOrthonormal) {
  const Model& m = procedural_model();
  for (int s = 0; s < 2; ++s) {
    const auto& C = m.hand_components[s];
    for (int a = 0; a < kHandPose; ++a)
      for (int b = 0; b < kHandPose; ++b) {
        double dot = 0;
        for (int i = 0; i < kHandPose; ++i) dot += C[a * kHandPose + i] * C[b * kHandPose + i];
        ASSERT_NEAR(dot, a == b ? 1.0 : 0.0, 1e-6);
      }
  }
}

TEST(Procedural, SeedChangesTheBasesNotTheBody) {
  const NpzMembers& a = testing_support::procedural_arrays();
  NpzMembers b = procedural_model_arrays(5);
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string& key = a[i].first;
    bool same = a[i].second.data == b[i].second.data;
    if (key == "v_template" || key == "f" || key == "weights" || key == "J_regressor") {
      EXPECT_TRUE(same) << key;
    }
    if (key == "shapedirs" || key == "posedirs" || key == "hands_componentsl") {
      EXPECT_FALSE(same) << key;
    }
  }
}

// The commands that default to the procedural model load it without writing a file: with
// $TMPDIR naming a file, not a folder, there is nowhere one could be written.
TEST(Procedural, LoadsWithoutWritingAFile) {
  const std::filesystem::path not_a_folder = testing_support::scratch_dir() / "tmpdir-is-a-file";
  { std::ofstream(not_a_folder) << "x"; }
  const char* saved = std::getenv("TMPDIR");
  const std::string before = saved ? saved : "";
  ::setenv("TMPDIR", not_a_folder.c_str(), 1);
  std::string error;
  Model loaded;
  try {
    loaded = load_procedural_model();
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (saved)
    ::setenv("TMPDIR", before.c_str(), 1);
  else
    ::unsetenv("TMPDIR");
  ASSERT_EQ(error, "");
  EXPECT_EQ(loaded.v_template, procedural_model().v_template);
  EXPECT_EQ(loaded.posedirs, procedural_model().posedirs);
}

}  // namespace
}  // namespace vkg::body
