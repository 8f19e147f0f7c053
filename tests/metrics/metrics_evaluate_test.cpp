// `evaluate` over folders: the reference against itself scores zero, baselines score worse,
// and bad inputs are errors naming the clip.
#include <gtest/gtest.h>

#include <cmath>

#include "io/error.h"
#include "metrics/evaluation.h"
#include "tests/body/procedural_fixture.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::metrics {
namespace {

using speaker::testing::ClipSpec;
using testing_support::procedural_model;

std::filesystem::path folder(const std::string& name, int clips, int frames) {
  auto dir = speaker::testing::fresh_dir(name);
  for (int i = 0; i < clips; ++i) {
    ClipSpec spec;
    spec.seed = uint32_t(30 + i);
    spec.frames = frames;
    speaker::testing::write_clip(dir, std::string("c").append(std::to_string(i)),
                                 procedural_model(), spec);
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

// The demo scores against the truth a model trained on fitted motion: another clip's captured
// motion is a column of its own, beside (not instead of) another clip's real motion.
TEST(Evaluate, AnotherClipsCapturedMotionIsAColumnOfItsOwn) {
  auto dir = folder("eval_captured_other", 2, 150);
  std::vector<EvaluationClip> clips = read_evaluation_clips({dir, {dir}, dir});
  const EvaluationTable plain = evaluate(clips, procedural_model());
  EXPECT_EQ(plain.columns.size(), 4u);
  // As captured, each clip's own motion: that column then scores as the reference does.
  clips[0].captured_other = clips[0].reference;
  clips[1].captured_other = clips[1].reference;
  const EvaluationTable t = evaluate(clips, procedural_model());
  ASSERT_EQ(t.columns.size(), 5u);
  EXPECT_EQ(t.columns[4], "other clip, captured");
  EXPECT_NEAR(value(t, "l1_pose", "other clip, captured"), 0.0, 1e-9);
  EXPECT_NEAR(value(t, "joint_error_mm", "other clip, captured"), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(value(t, "l1_pose", "other clip"), value(plain, "l1_pose", "other clip"));
  EXPECT_GT(value(t, "l1_pose", "other clip"), 0.01);
  EXPECT_NE(t.text().find("other clip, captured: the same with another clip's"), std::string::npos);

  auto error = [&] {
    try {
      evaluate(clips, procedural_model());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  clips[1].captured_other->expressions.resize(clips[1].captured_other->expressions.size() / 2);
  EXPECT_NE(error().find("clip 'c1': another clip's captured motion has 150 frames of 5"),
            std::string::npos)
      << error();
  clips[1].captured_other.reset();
  EXPECT_NE(error().find("clip 'c1': no captured motion of another clip"), std::string::npos)
      << error();
}

TEST(Evaluate, SeveralMotionSetsGivePairwiseDiversity) {
  auto ref = folder("eval_ref", 1, 140);
  auto other = speaker::testing::fresh_dir("eval_other");
  ClipSpec spec;
  spec.seed = 77;
  spec.frames = 140;
  speaker::testing::write_clip(other, "c0", procedural_model(), spec);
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
  auto short_set = speaker::testing::fresh_dir("eval_short");
  ClipSpec spec;
  spec.frames = 150;
  speaker::testing::write_clip(short_set, "c0", procedural_model(), spec);
  std::string e = read_error({ref, {short_set}, {}});
  EXPECT_NE(e.find("clip 'c1'"), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;

  spec.frames = 140;
  speaker::testing::write_clip(short_set, "c1", procedural_model(), spec);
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
}  // namespace vkg::metrics
