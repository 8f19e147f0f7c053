// A whole synthetic speaker from espeak-ng: the files other programs read, determinism, and
// the rules measured on the generated data as the metrics would measure them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>

#include "audio/clock.h"
#include "audio/decode.h"
#include "io/atomic_file.h"
#include "io/error.h"
#include "io/npz.h"
#include "synthetic/gesture_rules.h"
#include "tests/synthetic/synthetic_fixture.h"

namespace vkg::synthetic {
namespace {

const body::Model& model() {
  return testing_support::procedural_model();
}

#define REQUIRE_ESPEAK() \
  if (!testing::have_espeak()) GTEST_SKIP() << "espeak-ng is not installed"

std::filesystem::path clip_file(const ClipSummary& c, const char* extension) {
  return testing::test_speaker_dir() / (c.name + extension);
}

TEST(SyntheticSpeaker, ClipsCoverTheRequestedTimeInFourToTwentySeconds) {
  REQUIRE_ESPEAK();
  const SpeakerSummary& s = testing::test_speaker();
  ASSERT_GE(s.clips.size(), 2u);
  EXPECT_GE(s.seconds, 0.4 * 60);
  EXPECT_LT(s.seconds, 0.4 * 60 + 20);
  for (const ClipSummary& c : s.clips) {
    EXPECT_GE(c.seconds, kMinClipSeconds) << c.name;
    EXPECT_LE(c.seconds, kMaxClipSeconds) << c.name;
    EXPECT_FALSE(c.sentences.empty());
  }
}

TEST(SyntheticSpeaker, MotionHasTheAudiosFrameCountInTheAmassLayout) {
  REQUIRE_ESPEAK();
  for (const ClipSummary& c : testing::test_speaker().clips) {
    const audio::Audio a = audio::decode(clip_file(c, ".wav"));
    EXPECT_EQ(a.channels, 1);
    EXPECT_EQ(a.sample_rate, 22050);
    const int64_t frames = audio::Clock(30, a.sample_rate, int64_t(a.samples.size())).frames();
    EXPECT_EQ(c.frames, frames);
    // The WAV is 16-bit PCM (format 1, 16 bits per sample).
    const std::string wav = io::read_file(clip_file(c, ".wav"));
    ASSERT_GE(wav.size(), 44u);
    EXPECT_EQ(wav.substr(0, 4), "RIFF");
    EXPECT_EQ(uint8_t(wav[20]), 1);
    EXPECT_EQ(uint8_t(wav[34]), 16);

    io::NpzReader npz(clip_file(c, ".npz"));
    const auto T = size_t(frames);
    struct Expected {
      const char* key;
      const char* dtype;
      std::vector<size_t> shape;
    };
    for (const Expected& e : std::vector<Expected>{{"poses", "<f4", {T, 165}},
                                                   {"trans", "<f4", {T, 3}},
                                                   {"betas", "<f4", {10}},
                                                   {"expressions", "<f4", {T, 10}},
                                                   {"mocap_frame_rate", "<f8", {}}}) {
      const io::Array array = npz.read(e.key);
      EXPECT_EQ(array.dtype, e.dtype) << c.name << " " << e.key;
      EXPECT_EQ(array.shape, e.shape) << c.name << " " << e.key;
    }
    const body::Motion m = body::read_motion(clip_file(c, ".npz"));
    EXPECT_EQ(m.frame_rate, 30);
    EXPECT_EQ(m.frames, frames);
  }
}

TEST(SyntheticSpeaker, SpeakerJsonHoldsSeedStyleRulesAndClips) {
  REQUIRE_ESPEAK();
  const SpeakerSummary& s = testing::test_speaker();
  const auto j = nlohmann::json::parse(io::read_file(testing::test_speaker_dir() / "speaker.json"));
  EXPECT_EQ(j.at("seed").get<uint64_t>(), 7u);
  EXPECT_EQ(j.at("style").at("voice").get<std::string>(), s.style.voice);
  EXPECT_EQ(j.at("style").at("amplitude").get<double>(), s.style.amplitude);
  EXPECT_EQ(j.at("rules").size(), rule_table().size());
  ASSERT_EQ(j.at("clips").size(), s.clips.size());
  for (size_t i = 0; i < s.clips.size(); ++i) {
    EXPECT_EQ(j["clips"][i].at("name").get<std::string>(), s.clips[i].name);
    EXPECT_EQ(j["clips"][i].at("frames").get<int>(), s.clips[i].frames);
  }
}

TEST(SyntheticSpeaker, SameSeedGivesIdenticalBytesAnotherSeedAnotherSpeaker) {
  REQUIRE_ESPEAK();
  const SpeakerSummary& first = testing::test_speaker();
  SpeakerOptions o;
  o.out = testing_support::scratch_dir() / "speaker_seed7_again";
  o.minutes = 0.4;
  o.seed = 7;
  const SpeakerSummary again = make_speaker(o);
  ASSERT_EQ(again.clips.size(), first.clips.size());
  std::vector<std::string> names = {"speaker.json"};
  for (const ClipSummary& c : first.clips) {
    names.push_back(c.name + ".wav");
    names.push_back(c.name + ".npz");
  }
  for (const std::string& name : names)
    EXPECT_TRUE(io::read_file(testing::test_speaker_dir() / name) == io::read_file(o.out / name))
        << name << " differs between two runs with seed 7";

  o.out = testing_support::scratch_dir() / "speaker_seed8";
  o.seed = 8;
  o.minutes = 0.1;
  const SpeakerSummary other = make_speaker(o);
  EXPECT_NE(other.style.amplitude, first.style.amplitude);
  EXPECT_NE(other.style.rest_elbow, first.style.rest_elbow);
  EXPECT_NE(other.style.betas, first.style.betas);
  EXPECT_NE(io::read_file(o.out / "clip_000.wav"),
            io::read_file(testing::test_speaker_dir() / "clip_000.wav"));
}

TEST(SyntheticSpeaker, PausesInsideClipsAreAtMostOneAndAHalfSeconds) {
  REQUIRE_ESPEAK();
  int pauses = 0;
  for (const ClipSummary& c : testing::test_speaker().clips) {
    const audio::Prosody p = testing::clip_prosody(clip_file(c, ".wav"));
    for (const audio::Pause& pause : p.pauses) {
      if (pause.begin <= 0 || pause.end >= p.duration - 0.01) continue;  // lead-in, tail
      ++pauses;
      // 1.5 s drawn at most, plus the quiet tail of a final consonant.
      EXPECT_LE(pause.duration(), 1.7) << c.name << " at " << pause.begin;
    }
  }
  EXPECT_GE(pauses, 3);
}

TEST(SyntheticSpeaker, JawFollowsLoudness) {
  REQUIRE_ESPEAK();
  for (const ClipSummary& c : testing::test_speaker().clips) {
    const audio::Prosody p = testing::clip_prosody(clip_file(c, ".wav"));
    const audio::Audio a = audio::decode(clip_file(c, ".wav"));
    const audio::Clock clock(30, a.sample_rate, int64_t(a.samples.size()));
    const std::vector<float> loud = audio::on_clock(p.loudness, p.rate, clock);
    const body::Motion m = body::read_motion(clip_file(c, ".npz"));
    std::vector<double> jaw, loudness(loud.begin(), loud.end());
    for (int t = 0; t < m.frames; ++t) jaw.push_back(m.poses[size_t(t) * 165 + 3 * 22]);
    EXPECT_GT(testing::correlation(jaw, loudness), 0.8) << c.name;
  }
}

std::vector<double> both_wrist_strokes(const body::Motion& m) {
  auto found = testing::strokes(testing::joint_track(model(), m, 20), m.frame_rate);
  const auto right = testing::strokes(testing::joint_track(model(), m, 21), m.frame_rate);
  found.insert(found.end(), right.begin(), right.end());
  return found;
}

TEST(SyntheticSpeaker, StrokesFollowItsOwnBeatsNotAnotherClips) {
  REQUIRE_ESPEAK();
  const auto& clips = testing::test_speaker().clips;
  double own_sum = 0, other_sum = 0;
  for (size_t i = 0; i < clips.size(); ++i) {
    const ClipSummary& c = clips[i];
    const ClipSummary& other = clips[(i + 1) % clips.size()];
    const audio::Prosody p = testing::clip_prosody(clip_file(c, ".wav"));
    const auto own = both_wrist_strokes(body::read_motion(clip_file(c, ".npz")));
    const auto foreign = both_wrist_strokes(body::read_motion(clip_file(other, ".npz")));
    // Only the beats that the other clip's motion also covers.
    std::vector<double> beats;
    for (double b : audio::event_times(p.stressed))
      if (b < std::min(c.seconds, other.seconds)) beats.push_back(b);
    ASSERT_GE(beats.size(), 5u) << c.name;
    const double own_fraction = testing::fraction_with_stroke(beats, own);
    const double other_fraction = testing::fraction_with_stroke(beats, foreign);
    std::printf("%s: %zu beats, %.2f with a stroke within 100 ms (%s's motion: %.2f)\n",
                c.name.c_str(), beats.size(), own_fraction, other.name.c_str(), other_fraction);
    own_sum += own_fraction;
    other_sum += other_fraction;
  }
  const auto n = double(clips.size());
  EXPECT_GT(own_sum / n, 0.6);
  EXPECT_GT(own_sum / n, other_sum / n + 0.25);
}

TEST(SyntheticSpeaker, AModelFileGivesTheSameSpeakerAsTheBuiltInModel) {
  REQUIRE_ESPEAK();
  SpeakerOptions o;
  o.minutes = 0.1;
  o.seed = 9;
  o.out = testing_support::scratch_dir() / "speaker_builtin";
  make_speaker(o);
  o.out = testing_support::scratch_dir() / "speaker_model_file";
  o.model_path = testing_support::procedural_model_file().string();  // the same body, as a file
  const SpeakerSummary s = make_speaker(o);
  for (const ClipSummary& c : s.clips)
    EXPECT_TRUE(
        io::read_file(o.out / (c.name + ".npz")) ==
        io::read_file(testing_support::scratch_dir() / "speaker_builtin" / (c.name + ".npz")))
        << c.name;
  const auto j = nlohmann::json::parse(io::read_file(o.out / "speaker.json"));
  EXPECT_EQ(j.at("model").get<std::string>(), o.model_path);
}

TEST(SyntheticSpeaker, BadOptionsAreInputErrors) {
  SpeakerOptions o;
  o.out = testing_support::scratch_dir() / "never";
  o.minutes = 0;
  EXPECT_THROW(make_speaker(o), InputError);
  o.minutes = std::nan("");
  EXPECT_THROW(make_speaker(o), InputError);
  o.minutes = 0.1;
  o.model_path = (testing_support::scratch_dir() / "nowhere.npz").string();
  EXPECT_THROW(make_speaker(o), std::exception);
}

}  // namespace
}  // namespace vkg::synthetic
