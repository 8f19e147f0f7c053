// Prosody on signals whose syllables, pitch and pauses are known: voiced bursts at set times,
// levels and pitches, separated by silence.
#include "audio/prosody.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "audio/analysis.h"
#include "audio/decode.h"
#include "audio/resample.h"
#include "tests/audio/signals.h"

namespace vkg::audio {
namespace {

struct Burst {
  double begin, end;  // seconds
  double f0;          // Hz
  double amplitude;
};

// A 3 s clip: two loud 120 Hz syllables 0.1 s apart, a 1 s pause, a loud high-pitched one
// (the accent), then a quiet one (-20 dB).
const std::vector<Burst> kBursts = {{0.30, 0.50, 120, 0.3},
                                    {0.60, 0.80, 120, 0.3},
                                    {1.80, 2.00, 200, 0.3},
                                    {2.30, 2.50, 120, 0.03}};
constexpr double kSeconds = 2.8;

std::vector<float> bursts(double gain = 1) {
  std::vector<float> out(size_t(kSeconds * kSpeechRate), 0.0f);
  for (const Burst& b : kBursts) {
    auto voice = testing::harmonics(b.f0, 4000, b.amplitude * gain);
    for (auto i = size_t(b.begin * kSpeechRate); i < size_t(b.end * kSpeechRate); ++i)
      out[i] = float(voice(double(i) / kSpeechRate));
  }
  return out;
}

TEST(Prosody, OnsetsAtEverySyllableStart) {
  Prosody p = analyze_prosody(bursts());
  ASSERT_EQ(p.onsets.size(), kBursts.size());
  for (size_t i = 0; i < kBursts.size(); ++i)
    EXPECT_NEAR(p.onsets[i].time, kBursts[i].begin, 0.03) << "syllable " << i;
  // Nucleus strength: the loud syllables reach the top of the range, the quiet one half of it.
  EXPECT_GT(p.onsets[0].strength, 0.9);
  EXPECT_NEAR(p.onsets[3].strength, 0.5, 0.1);
}

TEST(Prosody, QuietSyllableIsNotStressed) {
  Prosody p = analyze_prosody(bursts());
  ASSERT_EQ(p.stressed.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(p.stressed[i].time, kBursts[i].begin, 0.03);
}

TEST(Prosody, AccentOnTheHighSyllableOnly) {
  Prosody p = analyze_prosody(bursts());
  ASSERT_EQ(p.accents.size(), 1u);
  EXPECT_GT(p.accents[0].time, kBursts[2].begin - 0.03);  // windows are centred
  EXPECT_LT(p.accents[0].time, kBursts[2].end);
  EXPECT_NEAR(p.accents[0].strength, std::log2(200.0 / 120.0), 0.1);  // octaves above the median
}

TEST(Prosody, PausesBetweenPhrases) {
  Prosody p = analyze_prosody(bursts());
  EXPECT_TRUE(p.in_pause(1.3, 0.8));
  EXPECT_FALSE(p.in_pause(0.55, 0.8));  // 0.1 s between syllables is no pause
  EXPECT_FALSE(p.in_pause(0.4, 0.15));
  EXPECT_TRUE(p.in_pause(0.1, 0.15));   // the silence before the first word
  EXPECT_TRUE(p.in_pause(2.75, 0.15));  // and after the last
  const Pause* long_pause = nullptr;
  for (const Pause& pause : p.pauses)
    if (pause.begin < 1.3 && pause.end > 1.3) long_pause = &pause;
  ASSERT_NE(long_pause, nullptr);
  EXPECT_NEAR(long_pause->begin, 0.80, 0.05);
  EXPECT_NEAR(long_pause->end, 1.80, 0.05);
}

TEST(Prosody, LoudnessIsRelativeToTheClip) {
  Prosody loud = analyze_prosody(bursts());
  Prosody quiet = analyze_prosody(bursts(0.05));  // 26 dB quieter
  ASSERT_EQ(loud.loudness.size(), quiet.loudness.size());
  double worst = 0;
  for (size_t j = 0; j < loud.loudness.size(); ++j)
    worst = std::max(worst, double(std::abs(loud.loudness[j] - quiet.loudness[j])));
  EXPECT_LT(worst, 1e-3);
  EXPECT_EQ(loud.onsets.size(), quiet.onsets.size());
  // The envelope is in [0, 1] and silent between phrases.
  auto [lo, hi] = std::minmax_element(loud.loudness.begin(), loud.loudness.end());
  EXPECT_GE(*lo, 0.0f);
  EXPECT_LE(*hi, 1.0f);
  EXPECT_LT(loud.loudness[size_t(1.3 * loud.rate)], 0.01f);
  EXPECT_GT(loud.loudness[size_t(0.4 * loud.rate)], 0.9f);
}

TEST(Prosody, SilenceHasNoEvents) {
  Prosody p = analyze_prosody(std::vector<float>(16000, 0.0f));
  EXPECT_TRUE(p.onsets.empty());
  EXPECT_TRUE(p.accents.empty());
  ASSERT_EQ(p.pauses.size(), 1u);
  EXPECT_NEAR(p.pauses[0].duration(), 1.0, 0.011);
}

TEST(Prosody, RejectsEmptyOrWrongRateTracks) {
  EXPECT_THROW(analyze_prosody(FeatureTrack{kAnalysisRate, {}}, 0), std::invalid_argument);
  FeatureTrack at_30{30, std::vector<float>(kFeatureDims * 4, 0.0f)};
  EXPECT_THROW(analyze_prosody(at_30, 0.1), std::invalid_argument);
}

TEST(Prosody, OnClockInterpolatesAndHolds) {
  std::vector<float> ramp(101);  // 1 s at 100 Hz: value = frame index
  for (size_t i = 0; i < ramp.size(); ++i) ramp[i] = float(i);
  Clock clock(30, 16000, 16000 + 8000);  // 1.5 s: 45 frames, the last 15 past the series
  std::vector<float> at = on_clock(ramp, 100, clock);
  ASSERT_EQ(at.size(), 45u);
  EXPECT_FLOAT_EQ(at[0], 0.0f);
  EXPECT_NEAR(at[1], 100.0 / 30.0, 1e-5);
  EXPECT_NEAR(at[29], 2900.0 / 30.0, 1e-4);
  EXPECT_FLOAT_EQ(at[40], 100.0f);
  EXPECT_THROW(on_clock({}, 100, clock), std::invalid_argument);
}

TEST(Prosody, RealSpeechHasASyllableRhythmAndItsPauses) {
  if (std::system("command -v espeak-ng >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "espeak-ng is not installed";
  const auto path = testing::temp_dir() / "prosody_sentence.wav";
  // 17 syllables, a one-second break, 8 more.
  const std::string command =
      "espeak-ng -m -w '" + path.string() +
      "' 'Here is the thing: we never really asked why the river turns north. "
      "<break time=\"1s\"/> Then it started to rain again.' 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const Audio audio = decode(path);
  const Prosody p = analyze_prosody(resample(audio.samples, audio.sample_rate, kSpeechRate));
  EXPECT_GE(p.onsets.size(), 18u);
  EXPECT_LE(p.onsets.size(), 30u);
  // Beats: a fraction of the syllables, at least 250 ms apart.
  EXPECT_GE(p.stressed.size(), 5u);
  EXPECT_LE(p.stressed.size(), p.onsets.size() / 2 + 1);
  for (size_t i = 1; i < p.stressed.size(); ++i)
    EXPECT_GE(p.stressed[i].time - p.stressed[i - 1].time, 0.25 - 1e-9);
  EXPECT_GE(p.accents.size(), 2u);
  // The break is a pause long enough to rest in (espeak-ng adds its own sentence gap).
  bool long_pause = false;
  for (const Pause& pause : p.pauses)
    long_pause |= pause.duration() >= 0.9 && pause.begin > 2 && pause.end < p.duration - 1;
  EXPECT_TRUE(long_pause);
}

}  // namespace
}  // namespace vkg::audio
