// The verdict lines on hand-made tables: each target at its edge, and a missing row.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "metrics/verdict.h"

namespace vkg::metrics {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// Columns: generated, reference (the truth), mean pose, other clip; `face` is the face vertex
// MSE.
EvaluationTable table(double l1div, double bc, double pose, double face, double jaw, double jitter,
                      double seams_visible) {
  EvaluationTable t;
  t.columns = {"generated", "reference", "mean pose", "other clip"};
  t.rows = {{"l1div", "", {l1div, 1.0, 0.0, 1.0}},
            {"beat_consistency", "", {bc, 0.5, 0.0, 0.4}},
            {"l1_pose", "", {pose, kNone, 0.5, 0.6}},
            {"face_mse_mm2", "", {face, kNone, 0.8, 1.1}},
            {"l1_face", "", {0.9, kNone, 0.8, 1.1}},  // shown, not judged
            {"jaw_loudness", "", {jaw, 0.99, 0.0, 0.05}},
            {"jitter_m_s2", "", {jitter, 2.0, 0.0, 2.0}},
            {"seams_visible", "", {seams_visible, 0.0, 0.0, 0.0}}};
  return t;
}

std::vector<bool> passes(const EvaluationTable& t) {
  std::vector<bool> out;
  for (const VerdictLine& l : verdict(t)) out.push_back(l.pass);
  return out;
}

TEST(Verdict, EveryTargetAtItsEdge) {
  using B = std::vector<bool>;
  EXPECT_EQ(passes(table(0.7, 0.45, 0.59, 0.79, 0.7, 3.0, 0)), (B{1, 1, 1, 1, 1}));
  EXPECT_EQ(passes(table(0.69, 0.45, 0.59, 0.79, 0.7, 3.0, 0)), (B{0, 1, 1, 1, 1}));
  // In sync needs both: above the other clip's 0.4 and 0.9 x the truth's 0.5.
  EXPECT_EQ(passes(table(0.7, 0.44, 0.59, 0.79, 0.7, 3.0, 0)), (B{1, 0, 1, 1, 1}));
  EXPECT_EQ(passes(table(0.7, 0.4, 0.59, 0.79, 0.7, 3.0, 0)), (B{1, 0, 1, 1, 1}));
  EXPECT_EQ(passes(table(0.7, 0.45, 0.6, 0.79, 0.7, 3.0, 0)), (B{1, 1, 0, 1, 1}));
  EXPECT_EQ(passes(table(0.7, 0.45, 0.59, 0.8, 0.7, 3.0, 0)), (B{1, 1, 1, 0, 1}));
  EXPECT_EQ(passes(table(0.7, 0.45, 0.59, 0.79, 0.69, 3.0, 0)), (B{1, 1, 1, 0, 1}));
  EXPECT_EQ(passes(table(0.7, 0.45, 0.59, 0.79, 0.7, 3.01, 0)), (B{1, 1, 1, 1, 0}));
  EXPECT_EQ(passes(table(0.7, 0.45, 0.59, 0.79, 0.7, 3.0, 0.1)), (B{1, 1, 1, 1, 0}));
}

// Against the truth, a model trained on captured motion is judged against another clip's
// captured motion where the table has it; beats still against another clip's real motion.
TEST(Verdict, AccurateAgainstAnotherClipsCapturedMotionWhereGiven) {
  EvaluationTable t = table(0.7, 0.45, 0.59, 0.79, 0.7, 3.0, 0);
  t.columns.push_back("other clip, captured");
  for (auto& row : t.rows) row.values.push_back(row.key == "l1_pose" ? 0.58 : 0.0);
  std::vector<VerdictLine> lines = verdict(t);
  EXPECT_FALSE(lines[2].pass) << lines[2].text();  // 0.59 is below 0.6 but not below 0.58
  EXPECT_NE(lines[2].text().find("another clip's captured motion 0.5800"), std::string::npos)
      << lines[2].text();
  EXPECT_TRUE(lines[1].pass) << lines[1].text();  // beat consistency 0 in the captured column
  t.rows[2].values.back() = 0.595;
  EXPECT_TRUE(verdict(t)[2].pass);
}

TEST(Verdict, FaceByVertexErrorWithTheL1Beside) {
  const std::vector<VerdictLine> lines = verdict(table(0.7, 0.45, 0.59, 0.79, 0.7, 3.0, 0));
  EXPECT_TRUE(lines[3].pass);  // L1 face 0.9 against the mean pose's 0.8 is shown only
  EXPECT_NE(lines[3].text().find("face vertex MSE 0.79 mm^2; mean pose 0.8"), std::string::npos)
      << lines[3].text();
  EXPECT_NE(lines[3].text().find("L1 face 0.9000, mean pose 0.8000"), std::string::npos)
      << lines[3].text();
}

TEST(Verdict, AMissingRowFailsItsLineAndSaysSo) {
  EvaluationTable t = table(0.8, 0.45, 0.5, 0.5, 0.9, 2.0, 0);
  t.rows.erase(t.rows.begin() + 1);  // no beat consistency (no audio)
  const std::vector<VerdictLine> lines = verdict(t);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_FALSE(lines[1].pass);
  EXPECT_NE(lines[1].text().find("no waveform-onset beat consistency"), std::string::npos);
  EXPECT_EQ(verdict_summary(lines), "4 of 5 pass; failing: in sync");
  EXPECT_NE(lines[0].text().find("lively: pass (L1div 0.8 m = 0.80 x the truth's 1"),
            std::string::npos)
      << lines[0].text();
}

}  // namespace
}  // namespace vkg::metrics
