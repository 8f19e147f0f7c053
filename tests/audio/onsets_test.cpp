// Waveform onsets (librosa's onset_detect at 16 kHz, hop 512) on signals whose events are
// known: clicks, tone bursts and voiced syllables planted in silence or low noise.
//
// What to expect of this detector, and so of every tolerance here: it reports an event at
// the first or second frame centre after it (up to 2 hops, 64 ms, late; a burst that goes on
// rising into the window, up to a frame later still), because librosa shifts the flux to
// make up for its 128 ms window; and at 16 kHz its 30 ms max window and wait are under one
// hop, so a sharp event may fire on two neighbouring frames.
#include "audio/onsets.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "tests/audio/signals.h"

namespace vkg::audio {
namespace {

constexpr int kRate = 16000;
constexpr double kHopSeconds = 512.0 / kRate;
// A noise floor that starts at sample 0 rises against the zero padding before it, which the
// detector (librosa's too) reports near 0.1 s; the planted events all come later.
constexpr double kSkipStart = 0.2;

std::vector<float> silence(double seconds) {
  return std::vector<float>(static_cast<size_t>(std::lround(seconds * kRate)), 0.0f);
}
// About -65 dBFS RMS: a quiet room on a close microphone.
std::vector<float> low_noise(double seconds) {
  return testing::noise(static_cast<size_t>(std::lround(seconds * kRate)), 0.001, 5);
}

size_t at(double seconds) {
  return static_cast<size_t>(std::lround(seconds * kRate));
}

void add_click(std::vector<float>& y, double time) {
  y[at(time)] += 0.5f;
}

// A tone switched on and off with raised-cosine ramps (`attack`, `release` seconds), so that
// its start is sharp and its end does not splatter across the spectrum.
void add_burst(std::vector<float>& y, const testing::Signal& sound, double begin, double length,
               double attack = 0.002, double release = 0.002) {
  for (size_t i = at(begin); i < at(begin + length) && i < y.size(); ++i) {
    const double t = static_cast<double>(i) / kRate - begin;
    double gain = 1;
    if (t < attack) gain = 0.5 - 0.5 * std::cos(std::numbers::pi * t / attack);
    if (length - t < release)
      gain = 0.5 - 0.5 * std::cos(std::numbers::pi * (length - t) / release);
    y[i] += static_cast<float>(gain * sound(static_cast<double>(i) / kRate));
  }
}

bool onset_between(const std::vector<double>& onsets, double after, double until) {
  for (double t : onsets)
    if (t > after && t <= until + 1e-9) return true;
  return false;
}

// Each event has an onset within (event, event + lag], and every onset from kSkipStart on
// lies within that span of some event: nothing is found anywhere else.
void expect_onsets_follow(const std::vector<double>& onsets, const std::vector<double>& events,
                          double lag) {
  for (double e : events) EXPECT_TRUE(onset_between(onsets, e, e + lag)) << "event at " << e;
  for (double t : onsets) {
    if (t < kSkipStart) continue;
    bool explained = false;
    for (double e : events) explained = explained || (t > e && t <= e + lag + 1e-9);
    EXPECT_TRUE(explained) << "onset at " << t << " follows no event";
  }
}

// Clicks 9 hops (288 ms) apart, at 57, 121, ... 505 samples after a frame centre: every
// eighth of a hop, the last one just before the next centre.
std::vector<double> click_times() {
  std::vector<double> times;
  for (int i = 0; i < 8; ++i) times.push_back(((16 + 9 * i) * 512 + 57 + 64 * i) / double{kRate});
  return times;
}

TEST(Onsets, EnvelopeIsAlignedAsLibrosaPadsIt) {
  // librosa pads the flux with lag + fft / (2 hop) = 3 zeros in front: the rise from frame
  // t - 1 to t lands on frame t + 2. A click on the centre of frame 40 first enters frame 39
  // (at half the window's height) through its leading edge, so the peak is on frame 41.
  std::vector<float> y = silence(3.0);
  y[40 * 512] = 0.5f;
  std::vector<double> env = onset_strength(y);
  ASSERT_EQ(env.size(), y.size() / 512 + 1);
  EXPECT_EQ(env[0], 0.0);
  EXPECT_EQ(env[1], 0.0);
  EXPECT_EQ(env[2], 0.0);
  size_t peak = 0;
  for (size_t k = 0; k < env.size(); ++k)
    if (env[k] > env[peak]) peak = k;
  EXPECT_EQ(peak, 41u);
  // A rise from the 80 dB floor to the click's level less 6 dB (half the window's height), in
  // every band alike: the area-normalised filters give a click the same level in all of them.
  EXPECT_NEAR(env[peak], 80 - 6.02, 0.2);
  EXPECT_EQ(waveform_onsets(y), std::vector<double>{41 * kHopSeconds});
}

TEST(Onsets, ClicksInSilence) {
  std::vector<float> y = silence(3.5);
  const std::vector<double> clicks = click_times();
  for (double c : clicks) add_click(y, c);
  const std::vector<double> onsets = waveform_onsets(y);
  // In silence even the window whose leading edge only grazes a click rises from the floor,
  // so the click is reported at the first frame centre after it, or when it lies within a
  // millisecond of that centre (505 samples on), at the next one.
  for (double c : clicks)
    EXPECT_TRUE(onset_between(onsets, c, c + kHopSeconds + 0.001)) << "click at " << c;
  expect_onsets_follow(onsets, clicks, 2 * kHopSeconds);
}

TEST(Onsets, ClicksInLowNoise) {
  std::vector<float> y = low_noise(3.5);
  const std::vector<double> clicks = click_times();
  for (double c : clicks) add_click(y, c);
  // The noise hides the click from a window that only grazes it, so it may be reported one
  // frame later than in silence.
  expect_onsets_follow(waveform_onsets(y), clicks, 2 * kHopSeconds);
}

TEST(Onsets, ToneBurstsInSilenceAndInLowNoise) {
  const std::vector<double> starts = {0.40, 0.93, 1.57, 2.20, 2.71};
  for (bool noisy : {false, true}) {
    std::vector<float> y = noisy ? low_noise(3.2) : silence(3.2);
    for (double s : starts) add_burst(y, testing::tone(1000, 0.3), s, 0.06);
    SCOPED_TRACE(noisy ? "in noise" : "in silence");
    expect_onsets_follow(waveform_onsets(y), starts, 2 * kHopSeconds);
  }
}

TEST(Onsets, SteadyToneOnlyAtItsStart) {
  for (bool noisy : {false, true}) {
    std::vector<float> y = noisy ? low_noise(3.0) : silence(3.0);
    add_burst(y, testing::tone(440, 0.3), 0.5, 10.0);  // on to the end of the clip
    SCOPED_TRACE(noisy ? "in noise" : "in silence");
    expect_onsets_follow(waveform_onsets(y), {0.5}, 2 * kHopSeconds);
  }
}

TEST(Onsets, WaitKeepsOnlyTheBurstsItsSpacingAllows) {
  // 30 ms bursts every 150 ms. The default wait (30 ms) is under one frame at 16 kHz, so
  // every burst is found; a wait of 0.25 s (7 frames) keeps every other one. A burst goes on
  // rising into the windows for its length, so it may fire up to 3 frames after its start.
  const double lag = 3 * kHopSeconds;
  std::vector<float> y = low_noise(2.5);
  std::vector<double> train;
  for (int i = 0; i < 8; ++i) train.push_back(0.5 + 0.15 * i);
  for (double s : train) add_burst(y, testing::tone(1500, 0.3), s, 0.03);
  expect_onsets_follow(waveform_onsets(y), train, lag);

  OnsetOptions slow;
  slow.wait = 0.25;
  std::vector<double> kept;
  for (double t : waveform_onsets(y, slow))
    if (t >= kSkipStart) kept.push_back(t);
  const std::vector<double> every_other = {train[0], train[2], train[4], train[6]};
  ASSERT_EQ(kept.size(), every_other.size());
  expect_onsets_follow(kept, every_other, lag);
  for (size_t i = 1; i < kept.size(); ++i) EXPECT_GT(kept[i] - kept[i - 1], 7 * kHopSeconds);
}

TEST(Onsets, SharpClickFiresOnTwoFramesUnlessTheMaxWindowIsWider) {
  // A click 400 samples after the centre of frame 40 rises through frames 39 and 40, both
  // far above the local mean. With librosa's defaults at 16 kHz the max window is the frame
  // itself, so both fire (reported at 41 and 42); a 70 ms pre_max (2 frames) keeps the first.
  std::vector<float> y = silence(3.0);
  y[40 * 512 + 400] = 0.5f;
  EXPECT_EQ(waveform_onsets(y), (std::vector<double>{41 * kHopSeconds, 42 * kHopSeconds}));
  OnsetOptions wide;
  wide.pre_max = 0.07;
  EXPECT_EQ(waveform_onsets(y, wide), std::vector<double>{41 * kHopSeconds});
}

// Voiced syllables of different pitch and loudness, with a 10 ms attack and a 50 ms decay,
// over low noise: a stand-in for speech.
std::vector<float> syllables(double gain = 1) {
  struct Syllable {
    double begin, length, f0, amplitude;
  };
  const Syllable list[] = {{0.42, 0.18, 120, 0.3},  {0.71, 0.12, 140, 0.2}, {1.13, 0.25, 110, 0.35},
                           {1.66, 0.15, 170, 0.25}, {2.07, 0.20, 125, 0.1}, {2.61, 0.30, 150, 0.3},
                           {3.30, 0.14, 115, 0.2}};
  std::vector<float> y = low_noise(4.0);
  for (const Syllable& s : list)
    add_burst(y, testing::harmonics(s.f0, 4000, s.amplitude), s.begin, s.length, 0.01, 0.05);
  for (float& v : y) v = static_cast<float>(v * gain);
  return y;
}

TEST(Onsets, DelayMovesOnsetsByTheDelay) {
  const std::vector<float> y = syllables();
  std::vector<float> delayed = silence(0.5);
  delayed.insert(delayed.end(), y.begin(), y.end());
  const std::vector<double> before = waveform_onsets(y);
  std::vector<double> after = waveform_onsets(delayed);
  for (double& t : after) t -= 0.5;
  ASSERT_GE(before.size(), 7u);  // at least one per syllable
  // 0.5 s is 15.6 hops, so the frames fall differently on the signal: every onset of each has
  // a partner in the other within one hop (a double firing may come or go).
  for (double t : before) EXPECT_TRUE(onset_between(after, t - kHopSeconds, t + kHopSeconds)) << t;
  for (double t : after) EXPECT_TRUE(onset_between(before, t - kHopSeconds, t + kHopSeconds)) << t;
}

TEST(Onsets, LevelDoesNotMatter) {
  // dB turns the gain into an offset that the flux differences remove. The noise keeps every
  // band above librosa's absolute 1e-10 floor even at a tenth of the level; in digital
  // silence that floor would cut the rise of the quieter copy short.
  const std::vector<double> loud = waveform_onsets(syllables());
  EXPECT_EQ(waveform_onsets(syllables(0.1)), loud);
  EXPECT_GE(loud.size(), 7u);
}

TEST(Onsets, EmptyShortAndFlatClipsHaveNone) {
  EXPECT_TRUE(onset_strength({}).empty());
  EXPECT_TRUE(waveform_onsets({}).empty());
  const std::vector<float> short_clip(100, 0.1f);
  EXPECT_EQ(onset_strength(short_clip).size(), 1u);
  EXPECT_TRUE(waveform_onsets(short_clip).empty());
  // Three frames: the envelope is all padding.
  std::vector<float> three_frames = silence(1100.0 / kRate);
  three_frames[600] = 0.5f;
  EXPECT_TRUE(waveform_onsets(three_frames).empty());
  EXPECT_TRUE(waveform_onsets(silence(2.0)).empty());
}

TEST(Onsets, RejectsNonFiniteSamplesAndBadOptions) {
  std::vector<float> y = silence(1.0);
  y[1234] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(waveform_onsets(y), std::invalid_argument);
  EXPECT_THROW(onset_strength(y), std::invalid_argument);
  y[1234] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(waveform_onsets(y), std::invalid_argument);
  y[1234] = 0;
  OnsetOptions bad;
  bad.hop = 0;
  EXPECT_THROW(waveform_onsets(y, bad), std::invalid_argument);
  bad = {};
  bad.fft = 1;
  EXPECT_THROW(waveform_onsets(y, bad), std::invalid_argument);
  bad = {};
  bad.delta = -0.1;
  EXPECT_THROW(waveform_onsets(y, bad), std::invalid_argument);
}

TEST(Onsets, AMinuteOfSpeechLikeAudio) {
  // 15 copies of the 4 s syllable clip: one frame per hop, and onsets in every copy. The
  // time is printed for the record, not asserted.
  const std::vector<float> clip = syllables();
  std::vector<float> y;
  for (int i = 0; i < 15; ++i) y.insert(y.end(), clip.begin(), clip.end());
  const auto start = std::chrono::steady_clock::now();
  const std::vector<double> onsets = waveform_onsets(y);
  const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
  std::cout << "[ timing   ] onsets of " << y.size() / kRate << " s: " << took.count() << " ms\n";
  EXPECT_EQ(onset_strength(y).size(), y.size() / 512 + 1);
  for (int i = 0; i < 15; ++i) EXPECT_TRUE(onset_between(onsets, 4.0 * i + 0.4, 4.0 * i + 0.6));
}

}  // namespace
}  // namespace vkg::audio
