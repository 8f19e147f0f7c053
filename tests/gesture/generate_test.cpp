// Recurrent generation: the window plan, output length for any clip, the split network
// agreeing with the whole one, seamless smoothing, reproducibility, and the stream of windows
// giving run()'s values bit for bit with final frames that never change afterwards.
#include "gesture/generate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/conformance.h"
#include "metrics/metrics.h"
#include "nn/graph.h"
#include "tests/common/test_device.h"

namespace vkg::gesture {
namespace {

using conformance::random_floats;
using testing_support::device;

TEST(GenerationWindows, StrideOneFrameOverlapLastAlignedToTheEnd) {
  using V = std::vector<uint32_t>;
  EXPECT_EQ(generation_windows(1, 128, 127), V{0});
  EXPECT_EQ(generation_windows(128, 128, 127), V{0});
  EXPECT_EQ(generation_windows(129, 128, 127), (V{0, 1}));
  EXPECT_EQ(generation_windows(255, 128, 127), (V{0, 127}));
  EXPECT_EQ(generation_windows(256, 128, 127), (V{0, 127, 128}));
  EXPECT_EQ(generation_windows(1000, 128, 127), (V{0, 127, 254, 381, 508, 635, 762, 872}));
  // The evaluation's seam rows look where generation switches windows.
  for (uint32_t frames : {1u, 127u, 128u, 129u, 254u, 255u, 256u, 300u, 1000u}) {
    const V starts = generation_windows(frames, 128, 127);
    const std::vector<int> seams = metrics::inference_seams(int(frames), 128, 127);
    EXPECT_EQ(V(seams.begin(), seams.end()), V(starts.begin() + 1, starts.end())) << frames;
  }
}

struct Net {
  nn::ParameterStore store;
  Audio2Gestures net{store, {.width = 16}};
  Net() { store.allocate(device(), 21); }
};

TEST(Generator, EveryLengthGetsExactlyItsFrames) {
  Net n;
  Generator gen(device(), n.net, n.store);
  auto pose = random_floats(59, 3);
  for (uint32_t frames : {1u, 127u, 128u, 129u, 1000u}) {
    auto features = random_floats(size_t(frames) * 29, frames);
    Generated g = gen.run(features, frames, pose);
    EXPECT_EQ(g.frames, frames);
    EXPECT_EQ(g.values.size(), size_t(frames) * 69) << frames;
    for (float v : g.values) ASSERT_TRUE(std::isfinite(v));
  }
}

// One window's generation against the whole network recorded as one graph: with batch
// statistics, BatchNorm over that window's own audio path; without, the running statistics.
TEST(Generator, FirstWindowIsTheWholeNetworkOnTheGivenPose) {
  Net n;
  auto features = random_floats(128 * 29, 4), pose = random_floats(59, 5);
  for (bool batch_statistics : {true, false}) {
    SCOPED_TRACE(batch_statistics ? "batch statistics" : "running statistics");
    Generator gen(device(), n.net, n.store,
                  {.filter = false, .batch_statistics = batch_statistics});
    Generated g = gen.run(features, 128, pose);

    Recording rec(device());
    nn::Graph graph(rec, batch_statistics ? nn::Pass::BatchStatistics : nn::Pass::Eval);
    nn::Value x = graph.input({1, 128, 29}), p = graph.input({1, 59});
    auto out = n.net(graph, x, p);
    nn::Value all = nn::concat(graph, {out.face, out.body, out.hands});
    graph.upload(x.tensor, features);
    graph.upload(p.tensor, pose);
    rec.submit();
    std::vector<float> want = graph.download(all.tensor);  // 69 x 128
    for (uint32_t t = 0; t < 128; ++t)
      for (uint32_t c = 0; c < 69; ++c)
        ASSERT_EQ(g.values[size_t(t) * 69 + c], want[size_t(c) * 128 + t]) << t << ", " << c;
  }
}

// Batch statistics: a speech's windows are normalised together per encoder batch, the batches
// of 17 windows are 9 and 8 whether at most 16 or 9 go in one (not 16 and 1), one batch of all
// 17 is another normalisation, and the running statistics stay as they were.
TEST(Generator, BatchStatisticsOverEvenEncoderBatchesLeaveTheRunningOnes) {
  Net n;
  const uint32_t frames = 127 * 16 + 128;  // 17 windows
  ASSERT_EQ(generation_windows(frames, 128, 127).size(), 17u);
  auto features = random_floats(size_t(frames) * 29, 51), pose = random_floats(59, 52);
  const std::vector<float> before = n.store.download();
  auto run = [&](uint32_t encoder_batch, bool batch_statistics) {
    Generator gen(device(), n.net, n.store,
                  {.batch_statistics = batch_statistics, .encoder_batch = encoder_batch});
    return gen.run(features, frames, pose).values;
  };
  const std::vector<float> at_most_16 = run(16, true);
  EXPECT_TRUE(run(9, true) == at_most_16);
  EXPECT_FALSE(run(17, true) == at_most_16);
  EXPECT_FALSE(run(16, false) == at_most_16);
  EXPECT_TRUE(n.store.download() == before);
}

// Speech shorter than a window is mostly its padding: it keeps the running statistics.
TEST(Generator, SpeechShorterThanAWindowKeepsTheRunningStatistics) {
  Net n;
  auto features = random_floats(100 * 29, 61), pose = random_floats(59, 62);
  Generator batch(device(), n.net, n.store),
      running(device(), n.net, n.store, {.batch_statistics = false});
  EXPECT_TRUE(batch.run(features, 100, pose).values == running.run(features, 100, pose).values);
}

// The largest frame-to-frame change of any channel at frame f (from f - 1).
double step_at(const Generated& g, uint32_t f) {
  double worst = 0;
  for (uint32_t c = 0; c < g.channels; ++c)
    worst = std::max(worst, double(std::abs(g.values[size_t(f) * g.channels + c] -
                                            g.values[size_t(f - 1) * g.channels + c])));
  return worst;
}

// The same speech through the same network with Eq. 2 and without (neither post-filtered).
std::pair<Generated, Generated> smoothed_and_raw(const Net& n, uint32_t frames, uint64_t seed) {
  auto features = random_floats(size_t(frames) * 29, seed), pose = random_floats(59, seed + 1);
  Generator smooth(device(), n.net, n.store, {.smooth = true, .filter = false});
  Generator raw(device(), n.net, n.store, {.smooth = false, .filter = false});
  return {smooth.run(features, frames, pose), raw.run(features, frames, pose)};
}

TEST(Generator, SmoothedSeamsAreNoLargerThanStepsWithinWindows) {
  Net n;
  const uint32_t frames = 600;
  const auto [a, b] = smoothed_and_raw(n, frames, 6);
  ASSERT_GT(a.window_starts.size(), 2u);
  double within = 0;
  for (uint32_t f = 1; f < frames; ++f) within += step_at(a, f) / (frames - 1);
  for (size_t k = 1; k < a.window_starts.size(); ++k) {
    uint32_t seam = a.window_starts[k];
    // The window begins exactly at the previous window's frame: the seam step is one of
    // the previous window's own steps.
    EXPECT_LE(step_at(a, seam), 3 * within) << "seam " << seam;
  }
  // Without smoothing a window's first frame is whatever the network made of the pose.
  double raw_jump = 0, smooth_jump = 0;
  for (size_t k = 1; k < a.window_starts.size(); ++k) {
    raw_jump += step_at(b, a.window_starts[k]);
    smooth_jump += step_at(a, a.window_starts[k]);
  }
  EXPECT_LT(smooth_jump, raw_jump);
}

// Seed Eq. 2 moves a window's first k frames by (1 - t/k) epsilon, one epsilon per window:
// smoothed minus unsmoothed output is that ramp after every seam and zero everywhere else.
// (600 frames: windows at 0, 127, 254, 381, 472, each handing on a frame the ramp does not
// touch, so both runs decode every window from the same pose.)
TEST(Generator, Eq2AddsOneRampPerWindowAndNothingElse) {
  Net n;
  const uint32_t frames = 600, k = GenerateOptions{}.smooth_frames;
  const auto [a, b] = smoothed_and_raw(n, frames, 8);
  ASSERT_EQ(a.window_starts, (std::vector<uint32_t>{0, 127, 254, 381, 472}));
  std::vector<int> ramp_step(frames, -1);  // t within a ramp, -1 outside
  for (size_t w = 1; w < a.window_starts.size(); ++w)
    for (uint32_t t = 0; t < k; ++t) ramp_step[a.window_starts[w] + t] = int(t);
  double largest_epsilon = 0;
  for (uint32_t f = 0; f < frames; ++f)
    for (uint32_t c = 0; c < a.channels; ++c) {
      const size_t at = size_t(f) * a.channels + c;
      const double moved = double(a.values[at]) - b.values[at];
      if (ramp_step[f] < 0) {
        ASSERT_EQ(moved, 0.0) << "frame " << f << " channel " << c;
        continue;
      }
      const size_t seam = size_t(f - uint32_t(ramp_step[f])) * a.channels + c;
      const double epsilon = double(a.values[seam]) - b.values[seam];
      largest_epsilon = std::max(largest_epsilon, std::abs(epsilon));
      const double want = (1.0 - double(ramp_step[f]) / k) * epsilon;
      ASSERT_NEAR(moved, want, 1e-6 * (1 + std::abs(b.values[at])))
          << "frame " << f << " (t = " << ramp_step[f] << ") channel " << c;
    }
  EXPECT_GT(largest_epsilon, 1e-3);  // the windows did disagree, so the ramps were tested
}

TEST(Generator, PostFilterIsSavitzkyGolayOverTheAssembledFrames) {
  Net n;
  for (uint32_t frames : {5u, 11u, 300u}) {
    auto features = random_floats(size_t(frames) * 29, 10), pose = random_floats(59, 11);
    Generator filtered(device(), n.net, n.store), raw(device(), n.net, n.store, {.filter = false});
    const Generated a = filtered.run(features, frames, pose), b = raw.run(features, frames, pose);
    EXPECT_EQ(a.values, body::SavitzkyGolay(11, 5)(b.values, frames, 69)) << frames;
    if (frames >= 11) {
      EXPECT_NE(a.values, b.values) << frames;
    }
  }
}

TEST(Generator, SameInputsSameOutputs) {
  Net n;
  auto features = random_floats(300 * 29, 8), pose = random_floats(59, 9);
  Generator gen(device(), n.net, n.store);
  Generated a = gen.run(features, 300, pose), b = gen.run(features, 300, pose);
  EXPECT_EQ(a.values, b.values);
}

// Streamed window by window, the values handed out as final are run()'s, and are never
// changed by later windows. A window makes final the frames up to the next window's start,
// less the post-filter's half window when it filters (`reach`).
void expect_stream_equals_run(Generator& gen, uint32_t frames, uint64_t seed, uint32_t reach) {
  SCOPED_TRACE(std::to_string(frames) + " frames");
  auto features = random_floats(size_t(frames) * 29, seed), pose = random_floats(59, seed + 1);
  const Generated whole = gen.run(features, frames, pose);
  GenerationStream stream = gen.stream(features, frames, pose);
  EXPECT_EQ(stream.windows(), whole.window_starts.size());
  EXPECT_EQ(stream.final_frames(), 0u);
  std::vector<float> handed;  // each frame's values when it became final
  uint32_t final_frames = 0, windows = 0;
  while (stream.next()) {
    ++windows;
    EXPECT_EQ(stream.windows_decoded(), windows);
    const uint32_t now = stream.final_frames();
    if (windows < stream.windows()) {
      const uint32_t start = whole.window_starts[windows];
      EXPECT_EQ(now, std::max(final_frames, start > reach ? start - reach : 0)) << windows;
    } else {
      EXPECT_GT(now, final_frames) << "the last window made no frame final";
    }
    const std::vector<float>& v = stream.generated().values;
    handed.insert(handed.end(), v.begin() + size_t(final_frames) * 69,
                  v.begin() + size_t(now) * 69);
    final_frames = now;
  }
  EXPECT_TRUE(stream.done());
  EXPECT_EQ(windows, whole.window_starts.size());
  EXPECT_EQ(final_frames, frames);
  EXPECT_FALSE(stream.next());
  ASSERT_EQ(handed.size(), whole.values.size());
  // Bit for bit (NaN-free, so == is the bitwise comparison).
  EXPECT_TRUE(handed == whole.values);
  const Generated taken = stream.take();
  EXPECT_TRUE(taken.values == whole.values);
  EXPECT_EQ(taken.window_starts, whole.window_starts);
}

TEST(GenerationStream, HandsOutRunsValuesWindowByWindowWithAndWithoutSmoothing) {
  Net n;
  for (bool smooth : {true, false})
    for (bool filter : {true, false}) {
      SCOPED_TRACE(std::string(smooth ? "smoothed" : "not smoothed") +
                   (filter ? ", filtered" : ", not filtered"));
      GenerateOptions options;
      options.smooth = smooth;
      options.filter = filter;
      Generator gen(device(), n.net, n.store, options);
      // 2200 frames: 18 windows, more than one encoder batch of 16.
      for (uint32_t frames : {1u, 127u, 128u, 129u, 1000u, 2200u})
        expect_stream_equals_run(gen, frames, frames, filter && frames >= 11 ? 5 : 0);
    }
}

TEST(GenerationStream, EncoderBatchesSmallerThanTheSpeechGiveTheSameAsOneBatch) {
  Net n;
  const uint32_t frames = 1000;  // 8 windows: 3 batches of 3, 3 and 2
  auto features = random_floats(size_t(frames) * 29, 31), pose = random_floats(59, 32);
  // Running statistics: how the windows are batched does not change their normalisation.
  GenerateOptions small, one;
  small.encoder_batch = 3;
  small.batch_statistics = one.batch_statistics = false;
  Generator batched(device(), n.net, n.store, small), whole(device(), n.net, n.store, one);
  const Generated a = batched.run(features, frames, pose), b = whole.run(features, frames, pose);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (size_t i = 0; i < a.values.size(); ++i)
    ASSERT_NEAR(a.values[i], b.values[i], 1e-4 * (1 + std::abs(b.values[i]))) << i;
  Generator again(device(), n.net, n.store, small);
  expect_stream_equals_run(again, frames, 33, 5);
}

TEST(GenerationStream, KeepsTheSmoothingItBeganWith) {
  Net n;
  const uint32_t frames = 400;
  auto features = random_floats(size_t(frames) * 29, 41), pose = random_floats(59, 42);
  Generator gen(device(), n.net, n.store);
  const Generated smoothed = gen.run(features, frames, pose);
  GenerationStream stream = gen.stream(features, frames, pose);
  gen.set_smoothing(false);
  EXPECT_TRUE(stream.take().values == smoothed.values);
  EXPECT_FALSE(gen.run(features, frames, pose).values == smoothed.values);
}

TEST(GenerationStream, BadInputsAreRefusedWhenTheStreamBegins) {
  Net n;
  Generator gen(device(), n.net, n.store);
  auto pose = random_floats(59, 3);
  auto features = random_floats(10 * 29, 4);
  EXPECT_THROW(gen.stream(features, 0, pose), std::invalid_argument);
  EXPECT_THROW(gen.stream(features, 11, pose), std::invalid_argument);
  EXPECT_THROW(gen.stream(features, 10, std::span(pose).first(58)), std::invalid_argument);
}

}  // namespace
}  // namespace vkg::gesture
