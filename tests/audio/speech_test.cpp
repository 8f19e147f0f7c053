// Real speech, from espeak-ng: the features must see the phrases and the pauses between them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "audio/analysis.h"
#include "audio/clock.h"
#include "audio/decode.h"
#include "audio/features.h"
#include "tests/audio/signals.h"

namespace vkg::audio {
namespace {

struct Segment {
  size_t begin;  // first frame
  size_t end;    // one past the last
};

// Frames above `threshold`, joined across dips shorter than `bridge` frames (the closures of
// stop consonants and the gaps between words).
std::vector<Segment> segments_above(const std::vector<double>& x, double threshold, size_t bridge) {
  std::vector<Segment> out;
  for (size_t t = 0; t < x.size(); ++t) {
    if (x[t] <= threshold) continue;
    if (!out.empty() && t - out.back().end < bridge)
      out.back().end = t + 1;
    else
      out.push_back({t, t + 1});
  }
  return out;
}

TEST(Speech, EnergyFollowsPhrasesAndPauses) {
  if (std::system("command -v espeak-ng >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "espeak-ng is not installed";
  auto path = testing::temp_dir() / "sentence.wav";
  std::string command =
      "espeak-ng -m -w '" + path.string() +
      "' 'The weather was lovely. <break time=\"1s\"/> We walked along the river. "
      "<break time=\"1s\"/> Then it started to rain.' 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  Audio audio = decode(path);
  FeatureTrack f = speech_features(audio, FeatureOptions{}, path.string());
  Clock clock(30, audio.sample_rate, static_cast<int64_t>(audio.samples.size()));
  ASSERT_EQ(f.frames(), static_cast<size_t>(clock.frames()));
  ASSERT_GT(f.frames(), 120u);  // three phrases and two one-second pauses

  std::vector<double> energy, voicing, level;
  for (size_t t = 0; t < f.frames(); ++t) {
    energy.push_back(f.values[t * kFeatureDims + kLogEnergy]);
    voicing.push_back(f.values[t * kFeatureDims + kVoicing]);
    // The same quantity measured independently, straight from the samples of the frame.
    SampleRange r = clock.samples(static_cast<int64_t>(t));
    double sum = 0;
    for (int64_t i = r.begin; i < r.end; ++i) sum += double{audio.samples[i]} * audio.samples[i];
    level.push_back(std::log(std::max(sum / static_cast<double>(r.size()), 1e-10)));
  }

  // Three phrases: the pauses are the only dips longer than 0.4 s.
  auto [quietest, loudest] = std::minmax_element(energy.begin(), energy.end());
  double threshold = (*quietest + *loudest) / 2;
  std::vector<Segment> phrases = segments_above(energy, threshold, 12);
  ASSERT_EQ(phrases.size(), 3u) << "threshold " << threshold;
  for (size_t i = 0; i + 1 < phrases.size(); ++i) {
    double pause = (phrases[i + 1].begin - phrases[i].end) / 30.0;
    EXPECT_GT(pause, 0.8) << "pause " << i;
    EXPECT_LT(pause, 1.4) << "pause " << i;
  }
  // The feature follows the frame-by-frame level of the samples.
  EXPECT_EQ(segments_above(level, threshold, 12).size(), 3u);
  double ma = 0, mb = 0, ab = 0, aa = 0, bb = 0;
  for (size_t t = 0; t < energy.size(); ++t) ma += energy[t], mb += level[t];
  ma /= static_cast<double>(energy.size());
  mb /= static_cast<double>(energy.size());
  for (size_t t = 0; t < energy.size(); ++t) {
    ab += (energy[t] - ma) * (level[t] - mb);
    aa += (energy[t] - ma) * (energy[t] - ma);
    bb += (level[t] - mb) * (level[t] - mb);
  }
  EXPECT_GT(ab / std::sqrt(aa * bb), 0.9);

  // Speech is voiced much of the time; the pauses never are.
  double voiced = 0;
  size_t speech_frames = 0;
  for (const Segment& s : phrases)
    for (size_t t = s.begin; t < s.end; ++t, ++speech_frames) voiced += voicing[t] > 0.5;
  EXPECT_GT(voiced / static_cast<double>(speech_frames), 0.3);
  for (size_t i = 0; i + 1 < phrases.size(); ++i)
    for (size_t t = phrases[i].end + 3; t + 3 < phrases[i + 1].begin; ++t)
      EXPECT_LT(voicing[t], 0.3) << t;

  // espeak-ng's default voice speaks at 70-200 Hz, and its pitch glides: no octave jumps.
  for (size_t t = 0; t < f.frames(); ++t) {
    double hz = 150 * std::exp2(f.values[t * kFeatureDims + kLogPitch]);
    EXPECT_GT(hz, 70) << t;
    EXPECT_LT(hz, 200) << t;
    if (t > 0) {
      double step =
          f.values[t * kFeatureDims + kLogPitch] - f.values[(t - 1) * kFeatureDims + kLogPitch];
      EXPECT_LT(std::fabs(step), 0.5) << t;
    }
  }
}

}  // namespace
}  // namespace vkg::audio
