// `evaluate` over folders: the reference against itself scores zero, baselines score worse,
// and bad inputs are errors naming the clip.
#include <gtest/gtest.h>

#include <cmath>

#include "io/error.h"
#include "speaker/evaluation.h"
#include "tests/body/procedural_fixture.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::speaker {
namespace {

using testing::ClipSpec;
using testing_support::procedural_model;

std::filesystem::path folder(const std::string& name, int clips, int frames) {
  auto dir = testing::fresh_dir(name);
  for (int i = 0; i < clips; ++i) {
    ClipSpec spec;
    spec.seed = uint32_t(30 + i);
    spec.frames = frames;
    testing::write_clip(dir, std::string("c").append(std::to_string(i)), procedural_model(), spec);
  }
  return dir;
}

double value(const EvaluationTable& t, const std::string& key, const std::string& column) {
  for (const auto& r : t.rows)
    if (r.key == key)
      for (size_t k = 0; k < t.columns.size(); ++k)
        if (t.columns[k] == column) return r.values[k];
  ADD_FAILURE() << "no row " << key << " in column " << column;
  return std::nan("");
}

std::string read_error(const EvaluationPaths& paths) {
  try {
    read_evaluation_clips(paths);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Evaluate, ReferenceAgainstItselfAndBaselines) {
  auto dir = folder("eval", 2, 150);
  const EvaluationTable t = evaluate(read_evaluation_clips({dir, {dir}, dir}), procedural_model());
  EXPECT_EQ(t.clips, 2);
  EXPECT_EQ(t.frames, 300);
  for (const char* key : {"l1_face", "l1_body", "l1_hands", "joint_error_mm", "velocity_error_mm_s",
                          "frechet_kinematic"})
    EXPECT_NEAR(value(t, key, "generated"), 0.0, 1e-9) << key;
  for (const char* key :
       {"l1_face", "l1_body", "l1_hands", "joint_error_mm", "frechet_kinematic"}) {
    EXPECT_GT(value(t, key, "mean pose"), 0.01) << key;
    EXPECT_TRUE(std::isnan(value(t, key, "reference"))) << key;
  }
  for (const char* key : {"l1_face", "l1_body", "l1_hands", "joint_error_mm"})
    EXPECT_GT(value(t, key, "other clip"), 0.01) << key;
  // Two clips of one length: the other-clip set is the reference set reordered, so the
  // distribution-level distance sees no difference while every synchronised one does.
  EXPECT_NEAR(value(t, "frechet_kinematic", "other clip"), 0.0, 1e-6);
  EXPECT_EQ(value(t, "l1_variance", "mean pose"), 0.0);
  EXPECT_EQ(value(t, "jitter_m_s2", "mean pose"), 0.0);
  EXPECT_EQ(value(t, "beat_consistency", "mean pose"), 0.0);
  EXPECT_GT(value(t, "l1_variance", "generated"), 0.1);
  EXPECT_EQ(value(t, "beat_consistency", "generated"), value(t, "beat_consistency", "reference"));
  EXPECT_NE(t.text().find("no learned encoder"), std::string::npos);
  EXPECT_NE(t.json().find("\"frechet_kinematic\""), std::string::npos);
}

// The demo's other clip against the truth is another clip's fitted motion: given, it replaces
// the next clip's reference in that column and nowhere else.
TEST(Evaluate, AGivenOtherClipMotionIsTheOtherClipColumn) {
  auto dir = folder("eval_given_other", 2, 150);
  std::vector<EvaluationClip> clips = read_evaluation_clips({dir, {dir}, dir});
  const EvaluationTable plain = evaluate(clips, procedural_model());
  // Each clip's "other" motion is the previous clip's reference: with two clips, the next one's
  // again, so nothing changes; then its own reference, so the column scores as the reference.
  clips[0].other = clips[1].reference;
  clips[1].other = clips[0].reference;
  const EvaluationTable same = evaluate(clips, procedural_model());
  EXPECT_DOUBLE_EQ(value(same, "l1_pose", "other clip"), value(plain, "l1_pose", "other clip"));
  clips[0].other = clips[0].reference;
  clips[1].other = clips[1].reference;
  const EvaluationTable own = evaluate(clips, procedural_model());
  EXPECT_GT(value(plain, "l1_pose", "other clip"), 0.01);
  EXPECT_NEAR(value(own, "l1_pose", "other clip"), 0.0, 1e-9);
  EXPECT_NEAR(value(own, "joint_error_mm", "other clip"), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(value(own, "l1_pose", "mean pose"), value(plain, "l1_pose", "mean pose"));
  EXPECT_NE(own.text().find("the motion given as another clip's"), std::string::npos);

  clips[1].other->expressions.resize(clips[1].other->expressions.size() / 2);
  try {
    evaluate(clips, procedural_model());
    ADD_FAILURE() << "a given other motion with half the expressions was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("clip 'c1'"), std::string::npos) << e.what();
  }
}

TEST(Evaluate, SeveralMotionSetsGivePairwiseDiversity) {
  auto ref = folder("eval_ref", 1, 140);
  auto other = testing::fresh_dir("eval_other");
  ClipSpec spec;
  spec.seed = 77;
  spec.frames = 140;
  testing::write_clip(other, "c0", procedural_model(), spec);
  const EvaluationTable t =
      evaluate(read_evaluation_clips({ref, {ref, ref}, {}}), procedural_model());
  EXPECT_EQ(value(t, "pairwise_l1", "generated"), 0.0);
  const EvaluationTable u =
      evaluate(read_evaluation_clips({ref, {ref, other}, {}}), procedural_model());
  EXPECT_GT(value(u, "pairwise_l1", "generated"), 0.1);
  for (const auto& r : u.rows) EXPECT_NE(r.key, "beat_consistency");  // no audio, no beats
}

TEST(Evaluate, BadInputsNameTheClip) {
  auto ref = folder("eval_bad_ref", 2, 150);
  auto short_set = testing::fresh_dir("eval_short");
  ClipSpec spec;
  spec.frames = 150;
  testing::write_clip(short_set, "c0", procedural_model(), spec);
  std::string e = read_error({ref, {short_set}, {}});
  EXPECT_NE(e.find("clip 'c1'"), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;

  spec.frames = 140;
  testing::write_clip(short_set, "c1", procedural_model(), spec);
  e = read_error({ref, {short_set}, {}});
  EXPECT_NE(e.find("clip 'c1'"), std::string::npos) << e;
  EXPECT_NE(e.find("140 frames"), std::string::npos) << e;

  e = read_error({ref, {ref / "c0.npz"}, {}});
  EXPECT_NE(e.find("must be a folder"), std::string::npos) << e;
  e = read_error({ref / "absent.npz", {ref}, {}});
  EXPECT_NE(e.find("absent.npz: no such file"), std::string::npos) << e;
  e = read_error({ref / "c0.npz", {ref / "c1.wav"}, {}});
  EXPECT_NE(e.find("clip 'c0'"), std::string::npos) << e;
}

}  // namespace
}  // namespace vkg::speaker
