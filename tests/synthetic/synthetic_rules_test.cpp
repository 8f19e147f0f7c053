// The synthetic speaker's parts without espeak-ng: styles, the grammar, the process error,
// and the gesture rules on prosody whose events are placed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "audio/clock.h"
#include "audio/prosody.h"
#include "body/joint_map.h"
#include "synthetic/espeak.h"
#include "synthetic/gesture_rules.h"
#include "synthetic/grammar.h"
#include "synthetic/style.h"
#include "tests/synthetic/synthetic_fixture.h"

namespace vkg::synthetic {
namespace {

// Distance between frames a and b of a joint track (frames x 3).
double distance(const std::vector<double>& track, int a, int b) {
  const size_t i = 3 * size_t(a), j = 3 * size_t(b);
  return std::hypot(track[i] - track[j], track[i + 1] - track[j + 1], track[i + 2] - track[j + 2]);
}

const body::Model& model() {
  return testing_support::procedural_model();
}

TEST(SyntheticStyle, SameSeedSameStyleOtherSeedsDiffer) {
  const Style a = draw_style(3), b = draw_style(3);
  EXPECT_EQ(a.voice, b.voice);
  EXPECT_EQ(a.amplitude, b.amplitude);
  EXPECT_EQ(a.betas, b.betas);
  // Over ten seeds every continuous constant takes ten different values, and both hands and
  // several voices occur.
  std::set<double> amplitudes, elbows, tempos;
  std::set<std::string> voices;
  std::set<int> hands;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const Style s = draw_style(seed);
    amplitudes.insert(s.amplitude);
    elbows.insert(s.rest_elbow);
    tempos.insert(s.tempo);
    voices.insert(s.voice);
    hands.insert(int(s.dominant_hand));
    EXPECT_GE(s.words_per_minute, 130);
    EXPECT_LE(s.words_per_minute, 190);
    EXPECT_GE(s.pitch, 35);
    EXPECT_LE(s.pitch, 65);
  }
  EXPECT_EQ(amplitudes.size(), 10u);
  EXPECT_EQ(elbows.size(), 10u);
  EXPECT_EQ(tempos.size(), 10u);
  EXPECT_GE(voices.size(), 5u);
  EXPECT_EQ(hands.size(), 2u);
}

TEST(SyntheticGrammar, ThousandsOfDistinctSentencesOfEveryKind) {
  Random r(11);
  std::set<std::string> sentences;
  int questions = 0, lists = 0, exclamations = 0;
  for (int i = 0; i < 5000; ++i) {
    const std::string s = compose_sentence(r);
    sentences.insert(s);
    questions += s.back() == '?';
    exclamations += s.back() == '!';
    lists += s.find(", and ") != std::string::npos;
    ASSERT_FALSE(s.empty());
    ASSERT_TRUE(std::isupper(static_cast<unsigned char>(s[0]))) << s;
  }
  EXPECT_GT(sentences.size(), 4000u);
  EXPECT_GT(questions, 500);
  EXPECT_GT(lists, 500);
  EXPECT_GT(exclamations, 300);
}

TEST(SyntheticEspeak, MissingProgramNamesTheDebianPackage) {
  Utterance u{"Hello there.", "en-us", 160, 50};
  try {
    speak(u, testing_support::scratch_dir(), "vkg-no-such-espeak-program");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Debian package espeak-ng"), std::string::npos)
        << e.what();
  }
}

// Prosody of silence with events placed by hand: beats every 0.7 s from 1 s to 7 s and one
// long pause from 7.5 s on; an accent at 3 s.
audio::Prosody placed_prosody(double seconds) {
  audio::Prosody p = audio::analyze_prosody(std::vector<float>(size_t(seconds * 16000), 0.0f));
  p.pauses.clear();
  p.pauses.push_back({7.5, seconds});
  for (int k = 0; k < 9; ++k) p.stressed.push_back({1 + 0.7 * k, 0.9});
  p.onsets = p.stressed;
  p.accents.push_back({3.0, 0.3});
  for (size_t j = 0; j < p.loudness.size(); ++j)
    p.loudness[j] = j < size_t(7.5 * p.rate) ? float(0.5 + 0.4 * std::sin(j * 0.3)) : 0.0f;
  return p;
}

struct Placed {
  audio::Prosody prosody = placed_prosody(10);
  audio::Clock clock{30, 16000, 160000};
};

TEST(SyntheticRules, FrameCountRestPoseAndConstants) {
  Placed in;
  RuleOptions options;
  const Style style = draw_style(5);
  const body::Motion m = motion_from_prosody(in.prosody, in.clock, style, model(), options);
  ASSERT_EQ(m.frames, 300);
  EXPECT_EQ(m.poses.size(), 300u * body::kFullPose);
  EXPECT_EQ(m.expression_count(), 10);
  ASSERT_EQ(m.betas.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(m.betas[size_t(k)], style.betas[size_t(k)]);
  for (int t = 0; t < m.frames; ++t) {
    const double* row = m.poses.data() + size_t(t) * body::kFullPose;
    // Facing the camera: SMPL-X's body turned by pi about x.
    EXPECT_EQ(row[0], M_PI);
    EXPECT_EQ(row[1], 0);
    EXPECT_EQ(row[2], 0);
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(m.translation[3 * size_t(t) + size_t(c)], m.translation[size_t(c)])
          << "seated: constant";
  }
  // The upper body is in front of the camera, centred: depth kDepth, small x.
  EXPECT_NEAR(m.translation[2], kDepth, 0.1);
  EXPECT_NEAR(m.translation[0], 0, 0.05);
}

TEST(SyntheticRules, JointLimitsHold) {
  Placed in;
  for (uint64_t seed = 0; seed < 6; ++seed) {
    RuleOptions options;
    options.clip_seed = seed;
    options.standing = seed % 2 == 1;
    const body::Motion m =
        motion_from_prosody(in.prosody, in.clock, draw_style(seed), model(), options);
    for (int t = 0; t < m.frames; ++t) {
      const double* row = m.poses.data() + size_t(t) * body::kFullPose;
      for (int k = 0; k < body::kFullPose; ++k) ASSERT_TRUE(std::isfinite(row[k]));
      // Elbows are hinges bending one way only: left about -y, right about +y.
      const double* left_elbow = row + 3 * 18;
      const double* right_elbow = row + 3 * 19;
      EXPECT_EQ(left_elbow[0], 0);
      EXPECT_EQ(left_elbow[2], 0);
      EXPECT_EQ(right_elbow[0], 0);
      EXPECT_EQ(right_elbow[2], 0);
      EXPECT_LE(left_elbow[1], -0.1 + 1e-12);
      EXPECT_GE(left_elbow[1], -2.3 - 1e-12);
      EXPECT_GE(right_elbow[1], 0.1 - 1e-12);
      EXPECT_LE(right_elbow[1], 2.3 + 1e-12);
      // Jaw opens, never past 0.5 rad, about x only.
      EXPECT_GE(row[3 * 22], 0);
      EXPECT_LE(row[3 * 22], 0.5);
      // Knees (seated) bend forward only.
      EXPECT_GE(row[3 * 4], 0);
      // Fingers (not thumbs): flexion about z beyond the mean hand within -0.3..0.7 rad,
      // toward the palm (negative z on the left, positive on the right); other axes as
      // the mean hand.
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? -1 : 1;
        const auto& mean = model().hand_mean[size_t(side)];
        for (int j = 0; j < 12; ++j) {
          const double* r = row + 3 * ((side == 0 ? 25 : 40) + j);
          EXPECT_EQ(r[0], mean[3 * size_t(j)]);
          EXPECT_EQ(r[1], mean[3 * size_t(j) + 1]);
          const double flex = sign * (r[2] - mean[3 * size_t(j) + 2]);
          EXPECT_GE(flex, -0.3);
          EXPECT_LE(flex, 0.7);
        }
      }
      // Head and neck stay within a comfortable range.
      for (int joint : {12, 15})
        for (int c = 0; c < 3; ++c) EXPECT_LT(std::abs(row[3 * joint + c]), 0.6);
    }
  }
}

TEST(SyntheticRules, StrokesLandOnTheBeats) {
  Placed in;
  RuleOptions options;
  Style style = draw_style(2);
  style.beat_probability = 1;  // every beat gets a stroke here
  const body::Motion m = motion_from_prosody(in.prosody, in.clock, style, model(), options);
  // Strokes of either hand (a beat may go to the other hand or to both).
  auto found = testing::strokes(testing::joint_track(model(), m, 20), 30);
  const auto right = testing::strokes(testing::joint_track(model(), m, 21), 30);
  found.insert(found.end(), right.begin(), right.end());
  const auto beats = audio::event_times(in.prosody.stressed);
  EXPECT_GE(testing::fraction_with_stroke(beats, found), 0.9);
  // Shifted by a third of the beat period, the same strokes miss the beats.
  std::vector<double> shifted(beats);
  for (double& b : shifted) b += 0.23;
  EXPECT_LE(testing::fraction_with_stroke(shifted, found), 0.2);
}

TEST(SyntheticRules, HandsRestInLongPauses) {
  Placed in;
  const Style style = draw_style(4);
  const body::Motion m = motion_from_prosody(in.prosody, in.clock, style, model(), RuleOptions{});
  const int elbow = style.dominant_hand == body::Side::Left ? 18 : 19;
  auto flexion = [&](double s) {
    return std::abs(m.poses[size_t(std::lround(s * 30)) * body::kFullPose + 3 * elbow + 1]);
  };
  // Deep in the pause the elbow is at the rest flexion; while speaking it is raised on average
  // (the ready pose, with strokes above and below it).
  EXPECT_NEAR(flexion(9.5), style.rest_elbow, 0.02);
  double speaking = 0;
  for (int t = 30; t < 210; ++t) speaking += flexion(t / 30.0) / 180;
  EXPECT_GT(speaking, style.rest_elbow + 0.1);
  // Still at rest in the pause: the wrist barely moves.
  const auto track = testing::joint_track(model(), m, elbow + 2);
  double travel = 0;
  for (int t = int(8.8 * 30); t + 1 < m.frames; ++t) travel += distance(track, t + 1, t);
  EXPECT_LT(travel, 0.02);
}

TEST(SyntheticRules, HeadNodsOnAccents) {
  Placed in;
  in.prosody.accents.clear();
  for (int k = 0; k < 6; ++k) in.prosody.accents.push_back({1.5 + k, 0.3});
  const Style style = draw_style(8);
  const body::Motion m = motion_from_prosody(in.prosody, in.clock, style, model(), RuleOptions{});
  // The head's pitch is the nod less the lean's compensation (gesture_rules.cpp).
  auto nod = [&](double s) {
    const auto t = size_t(std::lround(s * 30));
    return m.poses[t * body::kFullPose + 3 * 15] + 0.3 * style.lean * 1.0;
  };
  int nodded = 0;
  for (const audio::ProsodyEvent& a : in.prosody.accents) {
    const double at = nod(a.time + 0.05), between = nod(a.time + 0.5);
    EXPECT_NEAR(between, 0, 0.01) << "no nod half a second after the accent at " << a.time;
    if (at > 0.4 * style.nod) ++nodded;
    EXPECT_LT(at, 1.5 * style.nod);
  }
  EXPECT_GE(nodded, 4);  // 85 % of accents nod
}

TEST(SyntheticRules, SameAudioManyMotions) {
  Placed in;
  const Style style = draw_style(6);
  RuleOptions a, b;
  b.clip_seed = 1;
  const body::Motion ma = motion_from_prosody(in.prosody, in.clock, style, model(), a);
  const body::Motion mb = motion_from_prosody(in.prosody, in.clock, style, model(), b);
  double elbows = 0, jaw = 0;
  for (int t = 0; t < ma.frames; ++t)
    for (int joint : {18, 19}) {
      const size_t at = size_t(t) * body::kFullPose + 3 * size_t(joint) + 1;
      elbows += std::abs(ma.poses[at] - mb.poses[at]) / (2 * ma.frames);
      jaw = std::max(jaw, std::abs(ma.poses[size_t(t) * body::kFullPose + 66] -
                                   mb.poses[size_t(t) * body::kFullPose + 66]));
    }
  // The gestures differ (which beats, which hand, how big) while the jaw, tied to the
  // loudness, stays within its slow articulation sway.
  EXPECT_GT(elbows, 0.03);
  EXPECT_LT(jaw, 0.1 * style.jaw_gain * 2 + 1e-9);
}

TEST(SyntheticRules, StandingShiftsWeightWithFeetPlanted) {
  audio::Prosody p = placed_prosody(20);
  audio::Clock clock(30, 16000, 320000);
  RuleOptions options;
  options.standing = true;
  const body::Motion m = motion_from_prosody(p, clock, draw_style(1), model(), options);
  double lo = 1e9, hi = -1e9;
  for (int t = 0; t < m.frames; ++t) {
    lo = std::min(lo, m.translation[3 * size_t(t)]);
    hi = std::max(hi, m.translation[3 * size_t(t)]);
  }
  EXPECT_GT(hi - lo, 0.01) << "the pelvis moves sideways";
  for (int ankle : {7, 8}) {
    const auto track = testing::joint_track(model(), m, ankle);
    double drift = 0;
    for (int t = 1; t < m.frames; ++t) drift = std::max(drift, distance(track, t, 0));
    EXPECT_LT(drift, 0.002) << "ankle " << ankle << " stays planted";
  }
}

}  // namespace
}  // namespace vkg::synthetic
