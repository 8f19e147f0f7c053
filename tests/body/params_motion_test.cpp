// The per-frame parameter layout, hand PCA, and motion files.
#include <gtest/gtest.h>

#include <limits>

#include "body/motion.h"
#include "body/params.h"
#include "body/random_pose.h"
#include "io/npz.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::body {
namespace {

using testing_support::procedural_model;
using testing_support::scratch_dir;

TEST(Params, FullPoseLayoutIsGlobalBodyJawEyesHands) {
  const Model& m = procedural_model();
  FrameParams<double> p = FrameParams<double>::zero(m);
  p.global_orient[0] = 1;
  p.body_pose[62] = 2;
  p.jaw[1] = 3;
  p.left_eye[2] = 4;
  p.right_eye[0] = 5;
  p.left_hand[0] = 6;
  p.right_hand[44] = 7;
  auto pose = to_full_pose(p);
  EXPECT_EQ(pose[0], 1);
  EXPECT_EQ(pose[65], 2);
  EXPECT_EQ(pose[3 * 22 + 1], 3);
  EXPECT_EQ(pose[3 * 23 + 2], 4);
  EXPECT_EQ(pose[3 * 24], 5);
  EXPECT_EQ(pose[3 * 25], 6);
  EXPECT_EQ(pose[164], 7);
  FrameParams<double> q = FrameParams<double>::zero(m);
  set_full_pose<double>(pose, q);
  EXPECT_EQ(to_full_pose(q), pose);
}

TEST(Params, HandPcaAddsTheMeanUnlessFlat) {
  const Model& m = procedural_model();
  std::vector<double> coeffs = {0.5, -1.0, 2.0};
  auto flat = hand_pose_from_pca<double>(m, Side::Right, coeffs, true);
  auto with_mean = hand_pose_from_pca<double>(m, Side::Right, coeffs, false);
  for (int i = 0; i < kHandPose; ++i) {
    double want = 0;
    for (int k = 0; k < 3; ++k) want += coeffs[k] * m.hand_components[1][k * kHandPose + i];
    EXPECT_NEAR(flat[i], want, 1e-12);
    EXPECT_NEAR(with_mean[i], want + m.hand_mean[1][i], 1e-12);
  }
  auto absolute = hand_pose_absolute<double>(m, Side::Left, flat, false);
  EXPECT_NEAR(absolute[3], flat[3] + m.hand_mean[0][3], 1e-12);
  std::vector<double> too_many(46, 0.0);
  EXPECT_THROW(hand_pose_from_pca<double>(m, Side::Left, too_many, true), std::invalid_argument);
}

Motion sample_motion(int frames) {
  const Model& m = procedural_model();
  Motion motion;
  motion.frames = frames;
  motion.frame_rate = 30;
  for (const auto& p : random_frames(m, frames, 3)) {
    auto pose = to_full_pose(p);
    motion.poses.insert(motion.poses.end(), pose.begin(), pose.end());
    motion.translation.insert(motion.translation.end(), p.translation.begin(), p.translation.end());
    motion.expressions.insert(motion.expressions.end(), p.expression.begin(), p.expression.end());
    motion.betas = p.betas;
  }
  return motion;
}

TEST(Motion, RoundTripAndFrames) {
  Motion motion = sample_motion(4);
  auto path = scratch_dir() / "motion.npz";
  write_motion(path, motion);
  Motion back = read_motion(path);
  EXPECT_EQ(back.frames, 4);
  EXPECT_EQ(back.poses, motion.poses);  // float32-representable values
  EXPECT_EQ(back.expression_count(), 10);
  FrameParams<double> f = back.frame(procedural_model(), 2);
  EXPECT_EQ(to_full_pose(f)[7], motion.poses[2 * 165 + 7]);
  EXPECT_EQ(f.translation[1], motion.translation[7]);
  EXPECT_EQ(f.expression[9], motion.expressions[29]);
}

std::string motion_error(const std::vector<std::pair<std::string, io::Array>>& members,
                         const std::string& name) {
  auto path = scratch_dir() / (name + ".npz");
  io::write_npz(path, members);
  try {
    read_motion(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(read)";
}

TEST(Motion, BadFilesNameFileAndKey) {
  auto arr = [](size_t n, std::vector<size_t> shape, float fill = 0.1f) {
    std::vector<float> v(n, fill);
    return io::make_array(std::span<const float>(v), std::move(shape));
  };
  auto good = [&] {
    return std::vector<std::pair<std::string, io::Array>>{{"poses", arr(5 * 165, {5, 165})},
                                                          {"trans", arr(15, {5, 3})},
                                                          {"betas", arr(16, {16})},
                                                          {"expressions", arr(50, {5, 10})}};
  };
  EXPECT_EQ(motion_error(good(), "good"), "(read)");
  for (const char* key : {"poses", "trans", "betas", "expressions"}) {
    auto members = good();
    std::erase_if(members, [&](const auto& m) { return m.first == key; });
    EXPECT_NE(motion_error(members, "no_" + std::string(key))
                  .find("no_" + std::string(key) + ".npz: missing key '" + key + "'"),
              std::string::npos);
  }
  auto members = good();
  members[0].second = arr(5 * 164, {5, 164});
  EXPECT_NE(motion_error(members, "short").find("short.npz: poses: expected shape"),
            std::string::npos);
  members = good();
  members[1].second = arr(12, {4, 3});
  EXPECT_NE(motion_error(members, "trans").find("trans.npz: trans: expected shape [5, 3]"),
            std::string::npos);
  members = good();
  members[2].second = arr(9, {9});
  EXPECT_NE(motion_error(members, "betas").find("betas.npz: betas: expected at least 10"),
            std::string::npos);
  members = good();
  members[3].second = arr(45, {5, 9});
  EXPECT_NE(motion_error(members, "expr").find("expr.npz: expressions: expected at least 10"),
            std::string::npos);
  members = good();
  members[1].second = arr(15, {5, 3}, std::numeric_limits<float>::infinity());
  EXPECT_NE(motion_error(members, "inf").find("inf.npz: trans: non-finite"), std::string::npos);
}

}  // namespace
}  // namespace vkg::body
