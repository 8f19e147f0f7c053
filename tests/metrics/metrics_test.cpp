// The motion metrics on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "body/lbs_joints.h"
#include "metrics/metrics.h"
#include "speaker/dataset.h"
#include "speaker/motion_vector.h"
#include "tests/body/procedural_fixture.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::metrics {
namespace {

constexpr double kPi = 3.14159265358979323846;
using testing_support::procedural_model;

// One joint moving along x by `x(t)` metres, at 30 fps.
template <typename F>
JointTrack one_joint(int frames, F x) {
  JointTrack track;
  track.frames = frames;
  track.joints = {20};
  for (int t = 0; t < frames; ++t)
    track.positions.insert(track.positions.end(), {x(t / 30.0), 0, 0});
  return track;
}

TEST(Metrics, IdenticalMotionsScoreZero) {
  const body::Model& model = procedural_model();
  speaker::testing::ClipSpec spec;
  spec.frames = 90;
  body::Motion m = speaker::testing::smooth_motion(model, spec);
  const speaker::SpeakerModel s =
      speaker::fit_motion_model({{"m", &m}}, model, speaker::Posture::Auto);
  const std::vector<float> p = speaker::normalise_parameters(s, speaker::encode_motion(s, m));
  PartL1 l1 = part_l1(s.layout, p, p);
  EXPECT_EQ(l1.face, 0);
  EXPECT_EQ(l1.body, 0);
  EXPECT_EQ(l1.hands, 0);
  const body::JointSubset subset = body::joint_subset(model);
  JointTrack track = joint_track(model, subset, m, upper_body_joints());
  EXPECT_EQ(joint_error_mm(track, track), 0);
  EXPECT_EQ(velocity_error_mm_s(track, track), 0);
  JointTrack fj = select_joints(track, frechet_joints());
  std::vector<double> f = frechet_features(fj);
  const int dims = 6 * fj.count();
  ASSERT_EQ(f.size(), size_t(dims) * ((90 - kFrechetWindow) / kFrechetStride + 1));
  EXPECT_LT(frechet_distance(f, f, dims), 1e-9);

  // A copy moved 10 mm along z: every joint is 10 mm off, velocities agree.
  body::Motion moved = m;
  for (int t = 0; t < m.frames; ++t) moved.translation[3 * t + 2] += 0.01;
  JointTrack moved_track = joint_track(model, subset, moved, upper_body_joints());
  EXPECT_NEAR(joint_error_mm(track, moved_track), 10.0, 1e-9);
  EXPECT_NEAR(velocity_error_mm_s(track, moved_track), 0.0, 1e-9);
  std::vector<double> g = frechet_features(select_joints(moved_track, frechet_joints()));
  // Only the 24 joints' mean z positions move, by 0.01 m each; the covariances agree (up to
  // the square roots of their many near-zero eigenvalues: 144 dimensions, 21 windows).
  EXPECT_NEAR(frechet_distance(f, g, dims), 24 * 0.01 * 0.01, 1e-6);
}

TEST(Metrics, PartL1ByHand) {
  speaker::ParameterLayout layout;
  std::vector<float> ref(2 * 69, 0.0f), gen(2 * 69, 0.0f);
  for (int t = 0; t < 2; ++t) {
    for (int k = 0; k < 10; ++k) gen[t * 69 + k] = 1;            // face off by 1
    for (int k = 10; k < 45; ++k) gen[t * 69 + k] = t ? -2 : 2;  // body off by 2
    gen[t * 69 + 50] = 24;                                       // one hand channel of 24
  }
  PartL1 l1 = part_l1(layout, ref, gen);
  EXPECT_DOUBLE_EQ(l1.face, 1);
  EXPECT_DOUBLE_EQ(l1.body, 2);
  EXPECT_DOUBLE_EQ(l1.hands, 1);
  EXPECT_DOUBLE_EQ(l1.pose, (35 * 2 + 24) / 59.0);
}

TEST(Metrics, BeatsAtStopsAndConsistency) {
  // x = 0.1 (1 - cos(2 pi t)): the joint stops at every half second.
  auto swing = [](double shift) {
    return one_joint(300,
                     [shift](double t) { return 0.1 * (1 - std::cos(2 * kPi * (t + shift))); });
  };
  std::vector<double> beats = motion_beats(swing(0));
  ASSERT_EQ(beats.size(), 19u);  // 0.5 .. 9.5 s; the stops at 0 and 10 s are the clip's ends
  for (size_t i = 0; i < beats.size(); ++i) EXPECT_NEAR(beats[i], 0.5 * (i + 1), 1.0 / 30 + 1e-9);

  std::vector<double> audio;
  for (int k = 2; k <= 16; ++k) audio.push_back(0.5 * k);
  const double in_sync = beat_consistency_sum(audio, beats) / double(audio.size());
  const std::vector<double> late = motion_beats(swing(0.25));  // stops at 0.25 + 0.5k
  const double shifted = beat_consistency_sum(audio, late) / double(audio.size());
  EXPECT_GT(in_sync, 0.99);
  // 0.25 s is 7.5 frames: the stops are found at 0.233 or 0.267 s from the audio beats.
  EXPECT_NEAR(shifted, std::exp(-0.25 * 0.25 / (2 * kBeatSigma * kBeatSigma)), 0.04);
  EXPECT_LT(shifted, in_sync - 0.2);
  EXPECT_EQ(beat_hits(audio, beats), int(audio.size()));
  EXPECT_EQ(beat_hits(audio, late), 0);

  // By hand: beats 1.0 and 2.0 against motion beats 1.0 and 2.3.
  const double a[] = {1.0, 2.0}, m[] = {1.0, 2.3};
  EXPECT_NEAR(beat_consistency_sum(a, m), 1 + std::exp(-0.09 / 0.18), 1e-12);
  EXPECT_EQ(beat_consistency_sum(a, std::span<const double>()), 0);

  // A still joint has no beats.
  EXPECT_TRUE(motion_beats(one_joint(100, [](double) { return 0.3; })).empty());
}

// A joint moving along x at speed 0.4 + depth cos(2 pi (t - shift) / 0.6) m/s: its slowest
// frames are at shift + 0.3 + 0.6 k s (whole frames: 9 + 18 k at shift 0); mean speed 0.4.
JointTrack pulsing(double depth, double shift) {
  const double w = 2 * kPi / 0.6;
  return one_joint(300, [=](double t) { return 0.4 * t + depth / w * std::sin(w * (t - shift)); });
}

TEST(Metrics, JointBeatsAreTheSlowestFramesAboveTheFloor) {
  const JointTrack slowing = pulsing(0.2, 0);
  const std::vector<double> mean = joint_speed_sums(slowing).means();
  ASSERT_EQ(mean.size(), 1u);
  EXPECT_NEAR(mean[0], 0.4 / 30, 0.005 / 30);
  // Slowest at 0.2 / 0.4 = 0.5 of the mean, above the floor: 17 beats, 0.3 .. 9.9 s.
  const std::vector<double> beats = joint_beats(slowing, mean)[0];
  ASSERT_EQ(beats.size(), 17u);
  for (size_t i = 0; i < beats.size(); ++i) EXPECT_NEAR(beats[i], 0.3 + 0.6 * i, 1e-9);
  // Shifted by 0.2 s (6 frames), the beats move with it.
  const std::vector<double> later = joint_beats(pulsing(0.2, 0.2), mean)[0];
  ASSERT_FALSE(later.empty());
  EXPECT_NEAR(later.front(), 0.5, 1e-9);
  // Slowing to 0.02 / 0.4 of the mean (below the floor of 0.1) has no beat: rest is no stroke.
  EXPECT_TRUE(joint_beats(pulsing(0.38, 0), mean)[0].empty());
  // A still joint has none.
  EXPECT_TRUE(joint_beats(one_joint(100, [](double) { return 0.3; }), mean)[0].empty());
}

TEST(Metrics, OnsetBeatConsistencyByHand) {
  // Two joints: one with beats on the onsets, one 0.3 s late; the first 2 s and the last 2 s
  // of a 10 s clip are left out.
  const double all[] = {1.0, 2.5, 5.0, 9.0};
  const std::vector<double> onsets = inner_onsets(all, 10.0);
  EXPECT_EQ(onsets, (std::vector<double>{2.5, 5.0}));
  const std::vector<std::vector<double>> beats = {{2.5, 5.0}, {2.8, 5.3}};
  const double late = std::exp(-0.09 / (2 * kBeatSigma * kBeatSigma));
  EXPECT_NEAR(onset_beat_consistency_sum(onsets, beats), 2 * (1 + late) / 2, 1e-12);
  // A joint without beats scores 0 for every onset.
  EXPECT_NEAR(onset_beat_consistency_sum(onsets, {{2.5, 5.0}, {}}), 1.0, 1e-12);
}

TEST(Metrics, L1DivIsTheSummedDeviationFromTheMeanPosition) {
  // A joint at x = +-0.2 m on alternate frames: |x - mean| = 0.2 on its one moving coordinate.
  EXPECT_NEAR(
      l1_div(one_joint(60, [](double t) { return int(std::round(t * 30)) % 2 ? 0.2 : -0.2; })), 0.2,
      1e-12);
  EXPECT_EQ(l1_div(one_joint(60, [](double) { return 0.5; })), 0);
  // Two joints each 0.1 off in y and z: the per-frame sum adds their coordinates.
  JointTrack two;
  two.frames = 2;
  two.joints = {20, 21};
  two.positions = {0, 0.1, 0.1, 0, 0.1, 0.1, 0, -0.1, -0.1, 0, -0.1, -0.1};
  EXPECT_NEAR(l1_div(two), 4 * 0.1, 1e-12);
}

TEST(Metrics, DiversityOfAConstantMotionIsZero) {
  std::vector<float> still(50 * 4, 0.7f), moving(50 * 4);
  for (size_t i = 0; i < moving.size(); ++i) moving[i] = (i / 4) % 2 ? 1.0f : -1.0f;
  EXPECT_EQ(l1_variance(still, 4), 0);
  EXPECT_NEAR(l1_variance(moving, 4), 1.0, 1e-12);
  EXPECT_EQ(pairwise_l1({still, still}), 0);
  EXPECT_NEAR(pairwise_l1({still, moving}), (0.3 + 1.7) / 2, 1e-6);
}

TEST(Metrics, FrechetByHand) {
  // One dimension: N(1, 1) against N(4, 1) is 9; against N(1, 4) it is (1 - 2)^2 = 1.
  const double a[] = {0, 2}, b[] = {3, 5}, c[] = {-1, 3};
  EXPECT_NEAR(frechet_distance(a, b, 1), 9, 1e-12);
  EXPECT_NEAR(frechet_distance(a, c, 1), 1, 1e-12);
  // Two independent dimensions add.
  const double a2[] = {0, 0, 2, 2}, b2[] = {3, -1, 5, 3};
  EXPECT_NEAR(frechet_distance(a2, b2, 2), 9 + 1, 1e-12);
}

TEST(Metrics, JitterIsTheAcceleration) {
  // x = 0.5 * 2 t^2: acceleration 2 m/s^2 everywhere.
  EXPECT_NEAR(jitter(one_joint(60, [](double t) { return t * t; })), 2.0, 1e-9);
  EXPECT_NEAR(jitter(one_joint(60, [](double t) { return 0.4 * t; })), 0.0, 1e-9);
}

TEST(Metrics, InferenceSeamsAreWhereWindowsBegin) {
  EXPECT_EQ(inference_seams(300), std::vector<int>({127, 172}));
  EXPECT_EQ(inference_seams(128), std::vector<int>());
  EXPECT_EQ(inference_seams(254), std::vector<int>({126}));
  EXPECT_EQ(inference_seams(255), std::vector<int>({127}));
}

// A smooth one-channel motion (a slow sine) over 600 frames with seams at 127, 254, 381, 472,
// each given a planted defect by `plant` (frame, seam) -> added offset.
template <class Plant>
SeamContinuity planted(Plant plant) {
  const std::vector<int> seams = inference_seams(600);
  std::vector<float> p(600);
  for (int t = 0; t < 600; ++t) {
    double x = 0.3 * std::sin(t / 15.0);
    for (int s : seams) x += plant(t, s);
    p[size_t(t)] = float(x);
  }
  return seam_continuity(seam_samples(p, 1, seams));
}

TEST(Metrics, SeamContinuitySeesAJumpWhereverItLands) {
  const SeamContinuity clean = planted([](int, int) { return 0.0; });
  EXPECT_EQ(clean.seams, 4);
  EXPECT_GT(clean.stretches, 400);
  EXPECT_LE(clean.visible, 1);
  // The same statistic on the same smooth motion: seams are stretches like any other.
  EXPECT_LE(clean.seam_change, clean.change_p99);
  EXPECT_LE(clean.seam_acceleration, clean.acceleration_p99);
  // A step of 0.1 into the seam frame.
  const SeamContinuity step = planted([](int t, int s) { return t >= s ? 0.1 : 0.0; });
  EXPECT_EQ(step.visible, 4);
  EXPECT_GT(step.seam_change, 0.1);
  // The same step one frame later (what an Eq. 2 that corrected only the seam frame left):
  // a measure of the seam frame alone would call it smooth; the joint still shows it.
  const SeamContinuity moved = planted([](int t, int s) { return t >= s + 1 ? 0.1 : 0.0; });
  EXPECT_EQ(moved.visible, 4);
  EXPECT_GT(moved.seam_change, 0.1);
  // The step spread over the joint as Eq. 2's ramp, 0.1 (1 - t/10) before the seam's frame t:
  // per-frame changes of 0.01, far smaller than the step, and only a small kink.
  const SeamContinuity ramped = planted([](int t, int s) {
    if (t < s) return 0.0;
    return 0.1 - 0.1 * std::max(0.0, 1.0 - double(t - s) / kSeamReach);
  });
  EXPECT_LT(ramped.seam_change, 0.3 * step.seam_change);
  EXPECT_LT(ramped.seam_acceleration, 0.3 * step.seam_acceleration);
}

TEST(Metrics, SeamContinuityPoolsClipsAndSkipsSeamsAtTheEnds) {
  std::vector<float> p(40, 0.0f);
  for (int t = 20; t < 40; ++t) p[size_t(t)] = 1.0f;
  const std::vector<int> at_end = {35};  // its joint runs past the last frame
  EXPECT_TRUE(seam_samples(p, 1, at_end).seam_change.empty());
  const std::vector<int> inside = {20};
  SeamSamples a = seam_samples(p, 1, inside), b = a;
  a.append(b);
  ASSERT_EQ(a.seam_change.size(), 2u);
  EXPECT_DOUBLE_EQ(a.seam_change[0], 1.0);
  EXPECT_DOUBLE_EQ(a.seam_acceleration[0], 1.0);
  EXPECT_EQ(seam_continuity(a).visible, 2);
}

TEST(Metrics, CorrelationAndJawOpening) {
  const double a[] = {1, 2, 3, 4}, b[] = {2, 4, 6, 8}, c[] = {4, 3, 2, 1}, k[] = {5, 5, 5, 5};
  EXPECT_NEAR(pearson(a, b), 1, 1e-12);
  EXPECT_NEAR(pearson(a, c), -1, 1e-12);
  EXPECT_EQ(pearson(a, k), 0);
  std::vector<double> poses(2 * 165, 0.0);
  poses[66] = 0.3;
  poses[165 + 66] = 0.3;
  poses[165 + 67] = 0.4;
  EXPECT_EQ(jaw_opening(poses), std::vector<double>({0.3, 0.5}));
}

}  // namespace
}  // namespace vkg::metrics
