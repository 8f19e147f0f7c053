// Which validated checkpoint train --best and the demo keep.
#include <gtest/gtest.h>

#include "gesture/trainer.h"

namespace vkg::gesture {
namespace {

ValidationL1 validation(double l1, double liveliness, double jitter) {
  ValidationL1 v;
  v.face = v.body = v.hands = l1;
  v.liveliness = liveliness;
  v.jitter = jitter;
  v.clips = 2;
  return v;
}

TEST(BestCheckpoint, LivelyAndSmoothFirstThenSmoothAndLivelyThenL1) {
  BestCheckpoint best;
  EXPECT_TRUE(best.offer(validation(0.5, 0.2, 3.0), 10));    // the first is the best so far
  EXPECT_TRUE(best.offer(validation(0.9, 0.3, 1.2), 20));    // smooth beats jittery, L1 aside
  EXPECT_FALSE(best.offer(validation(0.4, 0.25, 1.0), 30));  // smooth but stiller
  EXPECT_TRUE(best.offer(validation(0.95, 0.6, 1.4), 40));   // smooth and livelier
  EXPECT_TRUE(best.offer(validation(0.99, 0.7, 1.5), 50));   // lively and smooth: the edge
  EXPECT_FALSE(best.offer(validation(0.3, 0.69, 0.5), 60));  // not lively enough, whatever L1
  EXPECT_TRUE(best.offer(validation(0.8, 1.1, 0.9), 70));    // both, nearer the motion's
  EXPECT_FALSE(best.offer(validation(0.8, 1.1, 0.9), 80));   // a tie keeps the first
  EXPECT_FALSE(best.offer(validation(0.4, 0.8, 0.9), 85));   // lower L1 but stiller
  EXPECT_EQ(best.step(), 70);
  EXPECT_DOUBLE_EQ(best.validation().mean(), 0.8);
  EXPECT_FALSE(best.offer(ValidationL1{}, 90));  // no clips: nothing validated
}

ValidationL1 with_seams(ValidationL1 v, int visible) {
  v.seams = 7;
  v.seams_visible = visible;
  return v;
}

// Smooth is the verdict's: jitter and no visible seam. A seam beyond the within-window 99th
// percentile on the validation clips orders the lively checkpoints (fewer seams first, then
// L1) below the lively and smooth ones, but a lively checkpoint with a seam is kept over a
// still smooth one: the seams of two validation clips recur from checkpoint to checkpoint.
TEST(BestCheckpoint, AVisibleSeamOrdersTheLivelyAndVetoesNone) {
  BestCheckpoint best;
  const ValidationL1 seamed = with_seams(validation(0.5, 1.0, 0.8), 1);
  EXPECT_FALSE(seamed.smooth());
  EXPECT_FALSE(seamed.wanted());
  EXPECT_TRUE(seamed.lively());
  EXPECT_TRUE(best.offer(validation(0.6, 0.4, 0.8), 10));  // smooth and muted
  EXPECT_TRUE(best.offer(seamed, 20));                     // lively beats it, seam and all
  EXPECT_FALSE(best.offer(with_seams(validation(0.3, 0.9, 0.8), 2), 30));  // more seams
  EXPECT_TRUE(best.offer(with_seams(validation(0.45, 0.9, 0.8), 1), 40));  // as many, lower L1
  EXPECT_FALSE(best.offer(with_seams(validation(0.3, 0.9, 1.6), 0), 50));  // jittery
  EXPECT_TRUE(best.offer(validation(0.7, 0.9, 0.9), 60));                  // wanted
  EXPECT_FALSE(best.offer(with_seams(validation(0.3, 1.0, 0.8), 1), 70));  // lower L1, a seam
  EXPECT_EQ(best.step(), 60);
}

TEST(BestCheckpoint, NotForMovingFarMoreThanTheMotion) {
  // A diverging step (validation L1 0.85 against 0.53, moving 4 times as much) is not kept
  // for its motion: among the smooth, 0.5 of the motion's liveliness is as far from it as 2.
  BestCheckpoint best;
  EXPECT_TRUE(best.offer(validation(0.53, 0.45, 0.8), 180));
  EXPECT_FALSE(best.offer(validation(0.85, 4.0, 1.2), 190));
  EXPECT_TRUE(best.offer(validation(0.54, 0.6, 0.9), 200));
  EXPECT_FALSE(best.offer(validation(0.50, 1.0 / 0.6 + 0.01, 0.9), 210));
  EXPECT_EQ(best.step(), 200);
  // Lively and smooth, but moving 1.5 times as much: not among the wanted.
  EXPECT_TRUE(best.offer(validation(0.9, 1.0, 1.0), 220));
  EXPECT_FALSE(best.offer(validation(0.1, 1.5, 0.9), 230));
  EXPECT_EQ(best.step(), 220);
}

TEST(BestCheckpoint, NeverWorseThanAnotherClipsMotion) {
  // The gate is another clip's real motion (here 1.40); the mean pose's L1 (here about 1.03) is
  // no gate: which hand strokes varies from beat to beat, so motion as lively as the speaker's
  // scores worse than holding still.
  BestCheckpoint best(1.40);
  EXPECT_TRUE(best.offer(validation(0.98, 0.32, 0.5), 20));
  EXPECT_TRUE(best.offer(validation(1.05, 0.8, 0.9), 200));   // worse than the mean pose
  EXPECT_FALSE(best.offer(validation(1.45, 1.0, 1.0), 210));  // worse than unrelated motion
  EXPECT_EQ(best.step(), 200);
}

TEST(BestCheckpoint, JitteryOnlyByL1) {
  BestCheckpoint best;
  EXPECT_TRUE(best.offer(validation(0.7, 0.9, 2.0), 1));
  EXPECT_FALSE(best.offer(validation(0.8, 1.0, 1.6), 2));
  EXPECT_TRUE(best.offer(validation(0.6, 0.1, 4.0), 3));
  EXPECT_EQ(best.step(), 3);
}

}  // namespace
}  // namespace vkg::gesture
