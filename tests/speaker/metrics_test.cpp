// The motion metrics on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "body/lbs_joints.h"
#include "speaker/dataset.h"
#include "speaker/metrics.h"
#include "speaker/parameters.h"
#include "tests/body/procedural_fixture.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::speaker {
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
  testing::ClipSpec spec;
  spec.frames = 90;
  body::Motion m = testing::smooth_motion(model, spec);
  const SpeakerModel s = fit_motion_model({{"m", &m}}, model, Posture::Auto);
  const std::vector<float> p = normalise_parameters(s, encode_motion(s, m));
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
  ParameterLayout layout;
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

TEST(Metrics, BoundaryJumpSeesSeams) {
  EXPECT_EQ(inference_seams(300), std::vector<int>({127, 172}));
  EXPECT_EQ(inference_seams(128), std::vector<int>());
  EXPECT_EQ(inference_seams(254), std::vector<int>({126}));
  EXPECT_EQ(inference_seams(255), std::vector<int>({127}));
  // A ramp of 0.01 per frame with a jump of 0.5 at each seam.
  std::vector<float> p(300);
  double x = 0;
  for (int t = 0; t < 300; ++t) {
    x += 0.01 + ((t == 127 || t == 172) ? 0.5 : 0.0);
    p[t] = float(x);
  }
  const std::vector<int> seams = inference_seams(300);
  BoundaryJump j = boundary_jump(p, 1, seams);
  EXPECT_EQ(j.seams, 2);
  EXPECT_NEAR(j.at_seams, 0.51, 1e-5);
  EXPECT_NEAR(j.within, 0.01, 1e-5);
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
}  // namespace vkg::speaker
