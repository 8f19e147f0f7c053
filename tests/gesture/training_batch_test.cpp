// The batch a DR² step trains on: seed Eq. 1's sequence noise on both branches, with the
// ramp's shape, m and sigma as configured, and the discriminator's real windows noised as
// the unpaired branch's initial pose.
#include "gesture/training_batch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tests/body/procedural_fixture.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::gesture {
namespace {

using testing_support::procedural_model;

const speaker::Dataset& dataset() {
  static const speaker::Dataset data = [] {
    auto dir = speaker::testing::fresh_dir("training_batch");
    for (uint32_t i = 0; i < 3; ++i) {
      speaker::testing::ClipSpec spec;
      spec.seed = 40 + i;
      spec.frames = 200 + 50 * int(i);
      speaker::testing::write_clip(dir, "clip" + std::to_string(i), procedural_model(), spec);
    }
    return speaker::Dataset::load(dir, procedural_model(), {.validation_fraction = 0});
  }();
  return data;
}

const Audio2GesturesConfig kConfig{.width = 16};
constexpr uint32_t kWindows = 8;

struct Noised {
  const std::vector<float>& clean;
  const std::vector<float>& noised;
  const std::vector<float>& pose;
  const char* what;
};

// Every pose channel of every window is clean + max(0, 1 - t/m) xi with xi = pose - clean's
// first frame; face channels are untouched. Returns the xi seen.
std::vector<double> check_ramps(const Noised& n, uint32_t m) {
  const uint32_t frames = kConfig.frames, outputs = kConfig.outputs(), face = kConfig.face();
  std::vector<double> xis;
  for (uint32_t i = 0; i < kWindows; ++i) {
    for (uint32_t ch = 0; ch < face; ++ch)
      for (uint32_t t = 0; t < frames; ++t) {
        const size_t at = (size_t(i) * outputs + ch) * frames + t;
        EXPECT_EQ(n.noised[at], n.clean[at]) << n.what << ": face channel " << ch;
      }
    for (uint32_t c = 0; c < kConfig.pose(); ++c) {
      const size_t row = (size_t(i) * outputs + face + c) * frames;
      const float pose = n.pose[size_t(i) * kConfig.pose() + c];
      EXPECT_EQ(n.noised[row], pose) << n.what << ": the sequence starts at the initial pose";
      const double xi = double(pose) - n.clean[row];
      xis.push_back(xi);
      for (uint32_t t = 0; t < frames; ++t) {
        const double weight = std::max(0.0, 1.0 - double(t) / m);
        const double moved = double(n.noised[row + t]) - n.clean[row + t];
        EXPECT_NEAR(moved, weight * xi, 2e-6 * (1 + std::abs(n.clean[row + t])))
            << n.what << ": window " << i << " channel " << c << " frame " << t;
      }
    }
  }
  return xis;
}

TEST(TrainingBatch, BothBranchesGetTheSequenceNoiseOfEq1) {
  for (uint32_t m : {10u, 4u}) {
    SCOPED_TRACE("m = " + std::to_string(m));
    TrainingBatch b;
    draw_training_batch(dataset(), kConfig, kWindows, {.sigma = 0.2, .noise_frames = m}, 5, 3, b);
    check_ramps({b.params_x, b.target_x, b.pose_x, "paired target"}, m);
    check_ramps({b.params_y, b.real_y, b.pose_y, "unpaired real windows"}, m);
  }
}

TEST(TrainingBatch, NoiseHasTheConfiguredSigmaAndIsDrawnAfreshPerBranch) {
  for (double sigma : {0.1, 0.3}) {
    double sum = 0, squares = 0, cross = 0;
    size_t count = 0;
    for (int64_t step = 0; step < 40; ++step) {
      TrainingBatch b;
      draw_training_batch(dataset(), kConfig, kWindows, {.sigma = sigma}, 7, step, b);
      const std::vector<double> x = check_ramps({b.params_x, b.target_x, b.pose_x, "x"}, 10);
      const std::vector<double> y = check_ramps({b.params_y, b.real_y, b.pose_y, "y"}, 10);
      for (size_t k = 0; k < x.size(); ++k) {
        sum += x[k] + y[k];
        squares += x[k] * x[k] + y[k] * y[k];
        cross += x[k] * y[k];
      }
      count += 2 * x.size();
    }
    // 40 steps x 8 windows x 59 channels x 2 branches = 37760 draws: the standard error of
    // the sample deviation is under 0.4 % of sigma, of the mean 0.5 % of sigma.
    const double mean = sum / count, deviation = std::sqrt(squares / count - mean * mean);
    EXPECT_NEAR(deviation, sigma, 0.02 * sigma);
    EXPECT_NEAR(mean, 0.0, 0.03 * sigma);
    EXPECT_NEAR(cross / (double(count) / 2), 0.0, 0.03 * sigma * sigma)
        << "x and y share their noise";
  }
}

TEST(TrainingBatch, ZeroSigmaLeavesTheClipsAsTheyAre) {
  TrainingBatch b;
  draw_training_batch(dataset(), kConfig, kWindows, {.sigma = 0}, 1, 0, b);
  EXPECT_EQ(b.target_x, b.params_x);
  EXPECT_EQ(b.real_y, b.params_y);
}

TEST(TrainingBatch, AnyStartDrawsWindowsAtEveryFrameOfTheTrainingClips) {
  // The clips hold 73 + 123 + 173 starts; strided, 4 + 5 + 7 windows.
  const speaker::Dataset& data = dataset();
  ASSERT_EQ(data.training_windows().size(), 16u);
  std::set<std::pair<int, int>> strided, any;
  for (int64_t step = 0; step < 60; ++step) {
    TrainingBatch b;
    for (bool any_start : {false, true}) {
      draw_training_batch(data, kConfig, kWindows, {.sigma = 0, .any_start = any_start}, 2, step,
                          b);
      // Which window each row is: its first frame's parameters against every clip's frames.
      for (uint32_t i = 0; i < kWindows; ++i) {
        const float first = b.params_x[size_t(i) * kConfig.outputs() * kConfig.frames +
                                       size_t(kConfig.face()) * kConfig.frames];
        for (int c = 0; c < int(data.clips().size()); ++c)
          for (int t = 0; t + speaker::kWindow <= data.clips()[c].frames; ++t)
            if (data.clips()[c].params[size_t(t) * data.parameters() + kConfig.face()] == first)
              (any_start ? any : strided).insert({c, t});
      }
    }
  }
  EXPECT_EQ(strided.size(), 16u);
  EXPECT_GT(any.size(), 200u);  // of 369 starts, 960 draws
}

TEST(TrainingBatch, SameSeedAndStepSameBatch) {
  TrainingBatch a, b, c;
  draw_training_batch(dataset(), kConfig, kWindows, {}, 9, 12, a);
  draw_training_batch(dataset(), kConfig, kWindows, {}, 9, 12, b);
  draw_training_batch(dataset(), kConfig, kWindows, {}, 9, 13, c);
  EXPECT_EQ(a.real_y, b.real_y);
  EXPECT_EQ(a.target_x, b.target_x);
  EXPECT_NE(a.target_x, c.target_x);
}

}  // namespace
}  // namespace vkg::gesture
