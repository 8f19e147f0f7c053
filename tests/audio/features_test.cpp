#include "audio/features.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "audio/analysis.h"
#include "tests/audio/signals.h"

namespace vkg::audio {
namespace {

using ::testing::HasSubstr;
using testing::Signal;

FeatureTrack features_of(const std::vector<float>& samples, int rate, bool normalize = false) {
  return speech_features(Audio{samples, rate, 1}, FeatureOptions{30, normalize}, "test");
}

float at(const FeatureTrack& track, size_t frame, size_t dim) {
  return track.values[frame * kFeatureDims + dim];
}

std::vector<float> column(const FeatureTrack& track, size_t dim, size_t begin = 0,
                          size_t end = SIZE_MAX) {
  std::vector<float> out;
  for (size_t t = begin; t < std::min(end, track.frames()); ++t) out.push_back(at(track, t, dim));
  return out;
}

double mean(const std::vector<float>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= static_cast<double>(a.size());
  mb /= static_cast<double>(b.size());
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return ab / std::sqrt(aa * bb);
}

// Squared distance over the cepstra only: the spectral shape, whatever the level.
double cepstral_distance(const FeatureTrack& a, size_t ta, const FeatureTrack& b, size_t tb) {
  double d = 0;
  for (size_t c = 0; c < kMfccCount; ++c) d += std::pow(at(a, ta, c) - at(b, tb, c), 2);
  return d;
}

TEST(Features, FrameCountsFollowTheClock) {
  struct Case {
    double seconds;
    int rate;
    size_t frames;
  };
  for (Case c : {Case{1.0, 16000, 30}, Case{1.033, 16000, 31}, Case{0.01, 16000, 0},
                 Case{60.0, 16000, 1800}, Case{1.033, 44100, 31}, Case{1.0, 8000, 30}}) {
    SCOPED_TRACE(c.seconds);
    auto x = testing::sample(testing::harmonics(150, 3000, 0.3), c.rate, c.seconds);
    FeatureTrack f = features_of(x, c.rate);
    EXPECT_EQ(f.frames(), c.frames);
    EXPECT_EQ(f.values.size(), c.frames * kFeatureDims);
    EXPECT_DOUBLE_EQ(f.rate, 30.0);
  }
}

TEST(Features, AnalysisFramesEvery10Ms) {
  std::vector<float> x(16000 + 159, 0.1f);
  EXPECT_EQ(analyze_speech(x).frames(), 101u);
  EXPECT_DOUBLE_EQ(analyze_speech(x).rate, 100.0);
  EXPECT_EQ(analyze_speech(std::vector<float>(1, 0.0f)).frames(), 1u);
}

TEST(Features, SilenceGivesFiniteFlooredValues) {
  FeatureTrack f = features_of(std::vector<float>(16000, 0.0f), 16000);
  ASSERT_EQ(f.frames(), 30u);
  for (float v : f.values) ASSERT_TRUE(std::isfinite(v));
  for (size_t t = 0; t < f.frames(); ++t) {
    EXPECT_NEAR(at(f, t, kLogEnergy), std::log(1e-10), 1e-4);
    EXPECT_EQ(at(f, t, kVoicing), 0.0f);
    EXPECT_EQ(at(f, t, kLogPitch), 0.0f);
    // A flat floored log-mel spectrum has no cepstral shape.
    for (size_t c = 0; c < kMfccCount; ++c) EXPECT_NEAR(at(f, t, c), 0.0f, 1e-4);
  }
}

TEST(Features, NormalisingSilenceIsAnError) {
  try {
    speech_features(Audio{std::vector<float>(16000, 1e-5f), 16000, 1}, FeatureOptions{30, true},
                    "quiet.wav");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("quiet.wav"));
    EXPECT_THAT(e.what(), HasSubstr("silent"));
  }
}

TEST(Features, LogEnergyTracksTheLevel) {
  // The faint noise puts every band above the floor at both levels.
  auto x = testing::sample(testing::tone(440, 0.5), 16000, 1.0);
  auto n = testing::noise(x.size(), 0.01, 3);
  for (size_t i = 0; i < x.size(); ++i) x[i] += n[i];
  std::vector<float> y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = 0.1f * x[i];
  auto loud = features_of(x, 16000);
  auto quiet = features_of(y, 16000);
  for (size_t t = 2; t < 28; ++t) {
    // Mean square of a sine is a^2 / 2 (the noise adds 0.03%).
    EXPECT_NEAR(at(loud, t, kLogEnergy), std::log(0.125), 0.01);
    EXPECT_NEAR(at(loud, t, kLogEnergy) - at(quiet, t, kLogEnergy), std::log(100.0), 0.01);
    // A level change moves only c0, which is not among the cepstra.
    EXPECT_LT(cepstral_distance(loud, t, quiet, t), 1e-6);
  }
}

TEST(Features, OnsetAppearsAtTheRightFrame) {
  Signal s = [](double t) { return t < 0.5 ? 0.0 : testing::harmonics(160, 3000, 0.4)(t); };
  FeatureTrack f = features_of(testing::sample(s, 16000, 1.0), 16000);
  // Frame t is the instant t/30; its 25 ms window reaches 12.5 ms either side.
  for (size_t t = 0; t < 30; ++t) {
    double time = t / 30.0;
    if (time < 0.5 - 0.0125 - 0.01) {
      EXPECT_LT(at(f, t, kLogEnergy), -20) << t;
      EXPECT_LT(at(f, t, kVoicing), 0.1) << t;
    } else if (time > 0.5 + 0.0125 + 0.02) {
      EXPECT_GT(at(f, t, kLogEnergy), -4) << t;
      EXPECT_GT(at(f, t, kVoicing), 0.9) << t;
    }
  }
}

TEST(Features, PitchOfAHarmonicVoice) {
  for (double f0 : {90.0, 120.0, 200.0, 310.0}) {
    SCOPED_TRACE(f0);
    FeatureTrack f =
        features_of(testing::sample(testing::harmonics(f0, 4000, 0.4), 16000, 1.0), 16000);
    for (size_t t = 2; t < 28; ++t) {
      EXPECT_NEAR(at(f, t, kLogPitch), std::log2(f0 / 150), 0.01) << t;  // 0.7% in frequency
      EXPECT_GT(at(f, t, kVoicing), 0.95) << t;
    }
  }
}

TEST(Features, NoiseIsUnvoicedAndPitchIsBridged) {
  // Voice, then noise, then a voice an octave higher: the pitch glides across the noise.
  auto x = testing::sample(testing::harmonics(100, 4000, 0.4), 16000, 0.5);
  auto n = testing::noise(8000, 0.3, 11);
  auto y = testing::sample(testing::harmonics(200, 4000, 0.4), 16000, 0.5);
  x.insert(x.end(), n.begin(), n.end());
  x.insert(x.end(), y.begin(), y.end());
  FeatureTrack f = features_of(x, 16000);
  ASSERT_EQ(f.frames(), 45u);
  for (size_t t = 17; t < 28; ++t) EXPECT_LT(at(f, t, kVoicing), 0.4) << t;
  std::vector<float> gap = column(f, kLogPitch, 17, 28);
  EXPECT_TRUE(std::is_sorted(gap.begin(), gap.end()));
  EXPECT_GT(gap.front(), std::log2(100 / 150.0) - 0.02);
  EXPECT_LT(gap.back(), std::log2(200 / 150.0) + 0.02);
  EXPECT_NEAR(at(f, 5, kLogPitch), std::log2(100 / 150.0), 0.01);
  EXPECT_NEAR(at(f, 40, kLogPitch), std::log2(200 / 150.0), 0.01);
}

// At the end of a phrase the 40 ms pitch window still sees the voice after the frame's own
// instant has gone quiet; neither that nor the silence after may move the pitch.
TEST(Features, PitchHoldsSteadyThroughAnOffset) {
  Signal s = [](double t) { return t < 0.5 ? testing::harmonics(100, 4000, 0.4)(t) : 0.0; };
  FeatureTrack f = features_of(testing::sample(s, 16000, 1.0), 16000);
  for (size_t t = 1; t < f.frames(); ++t) {
    EXPECT_NEAR(at(f, t, kLogPitch), std::log2(100 / 150.0), 0.01) << t;
    if (t / 30.0 > 0.5 + 0.0125) {
      EXPECT_LT(at(f, t, kVoicing), 0.01) << t;
    }
  }
}

// A slow sweep looks, at each instant, like a steady tone at its momentary frequency.
TEST(Features, ChirpSpectrumFollowsItsFrequency) {
  const double seconds = 4, from = 300, to = 6000;
  FeatureTrack chirp = features_of(
      testing::sample(testing::log_chirp(from, to, seconds, 0.4), 16000, seconds), 16000);
  const std::vector<double> probes = {500, 1000, 2000, 4000};
  std::vector<FeatureTrack> tones;
  for (double hz : probes)
    tones.push_back(features_of(testing::sample(testing::tone(hz, 0.4), 16000, 0.5), 16000));
  for (size_t i = 0; i < probes.size(); ++i) {
    SCOPED_TRACE(probes[i]);
    double when = std::log(probes[i] / from) / std::log(to / from) * seconds;
    auto frame = static_cast<size_t>(std::lround(when * 30));
    size_t nearest = 0;
    for (size_t j = 1; j < probes.size(); ++j)
      if (cepstral_distance(chirp, frame, tones[j], 7) <
          cepstral_distance(chirp, frame, tones[nearest], 7))
        nearest = j;
    EXPECT_EQ(nearest, i);
  }
  // c1 weighs low bands positively and high bands negatively, so it falls as the sweep rises.
  std::vector<double> time, c1;
  for (size_t t = 3; t + 3 < chirp.frames(); ++t) {
    time.push_back(static_cast<double>(t));
    c1.push_back(at(chirp, t, 0));
  }
  EXPECT_LT(correlation(time, c1), -0.9);
  // The level stays constant through the sweep.
  std::vector<float> energy = column(chirp, kLogEnergy, 3, chirp.frames() - 3);
  auto [lo, hi] = std::minmax_element(energy.begin(), energy.end());
  EXPECT_LT(*hi - *lo, 0.05);
}

// The same sound recorded at another rate gives the same features. The sound stays in the
// resampler's flat pass band: below 7 kHz, and below 3.3 kHz for an 8 kHz recording.
// Tolerances (measured errors are 3-10x smaller): 3e-4 everywhere for rates above 16 kHz;
// for 8 kHz 0.01 on the cepstra, whose top bands see only window leakage near the floor,
// and 1e-4 on energy, pitch and voicing.
TEST(Features, SampleRateDoesNotMatter) {
  const double seconds = 2;
  // Every component is smooth in time, so the sound really has nothing above max_hz.
  auto sound = [seconds](double max_hz) -> Signal {
    Signal sweep = testing::log_chirp(150, max_hz - 300, seconds, 0.2);
    return [=](double t) {
      const double pi = std::numbers::pi;
      double f0 = 110 + 40 * std::sin(2 * pi * 1.5 * t);  // a gliding voice
      double phase = 2 * pi * (110 * t - 40 / (2 * pi * 1.5) * std::cos(2 * pi * 1.5 * t));
      double voice = 0;
      for (int h = 1; h * f0 < max_hz; ++h) {
        double taper = std::clamp((max_hz - h * f0) / 1000, 0.0, 1.0);
        voice += taper * std::sin(h * phase) / h;
      }
      double envelope = 0.55 - 0.45 * std::cos(2 * pi * 2 * t);
      return envelope * 0.2 * voice + sweep(t);
    };
  };
  struct Case {
    int rate;
    double max_hz;
    double cepstra_tolerance;
    double prosody_tolerance;
  };
  for (Case c : {Case{8000, 3300, 0.01, 1e-4}, Case{22050, 7000, 3e-4, 3e-4},
                 Case{44100, 7000, 3e-4, 3e-4}, Case{48000, 7000, 3e-4, 3e-4}}) {
    SCOPED_TRACE(c.rate);
    Signal s = sound(c.max_hz);
    FeatureTrack reference = features_of(testing::sample(s, 16000, seconds), 16000);
    FeatureTrack other = features_of(testing::sample(s, c.rate, seconds), c.rate);
    ASSERT_EQ(other.frames(), reference.frames());
    for (size_t t = 1; t + 1 < reference.frames(); ++t)
      for (size_t d = 0; d < kFeatureDims; ++d)
        ASSERT_NEAR(at(other, t, d), at(reference, t, d),
                    d < kMfccCount ? c.cepstra_tolerance : c.prosody_tolerance)
            << "frame " << t << " dim " << d;
  }
}

TEST(Features, StereoEqualsTheMonoMix) {
  auto left = testing::sample(testing::harmonics(140, 5000, 0.5), 44100, 1.0);
  auto right = testing::sample(testing::log_chirp(500, 5000, 1.0, 0.3), 44100, 1.0);
  std::vector<float> stereo, mix;
  for (size_t i = 0; i < left.size(); ++i) {
    stereo.insert(stereo.end(), {left[i], right[i]});
    mix.push_back((left[i] + right[i]) / 2);
  }
  auto stereo_path = testing::temp_dir() / "features_stereo.wav";
  auto mono_path = testing::temp_dir() / "features_mono.wav";
  testing::write_audio(stereo_path, stereo, 44100, 2);
  testing::write_audio(mono_path, mix, 44100, 1);
  FeatureTrack a = speech_features(stereo_path, FeatureOptions{});
  FeatureTrack b = speech_features(mono_path, FeatureOptions{});
  ASSERT_EQ(a.frames(), 30u);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (size_t i = 0; i < a.values.size(); ++i) ASSERT_NEAR(a.values[i], b.values[i], 1e-5) << i;
  // ...and differs from either channel alone, so the comparison means something.
  FeatureTrack l = features_of(left, 44100);
  EXPECT_GT(cepstral_distance(a, 15, l, 15), 0.1);
}

TEST(Features, NormalisedFeaturesAreStandardised) {
  Signal s = [](double t) {
    double envelope = 0.5 + 0.45 * std::sin(2 * std::numbers::pi * 0.7 * t);
    return envelope * (testing::harmonics(120 + 30 * t, 4000, 0.4)(t) +
                       testing::log_chirp(200, 6000, 3, 0.1)(t));
  };
  auto x = testing::sample(s, 16000, 3.0);
  FeatureTrack raw = analyze_speech(x);
  normalize(raw);
  for (size_t d = 0; d < kFeatureDims; ++d) {
    std::vector<float> v = column(raw, d);
    double m = mean(v);
    double var = 0;
    for (float e : v) var += (e - m) * (e - m);
    EXPECT_NEAR(m, 0, 1e-4) << d;
    EXPECT_NEAR(var / static_cast<double>(v.size()), 1, 1e-3) << d;
  }
  FeatureTrack video = features_of(x, 16000, true);
  ASSERT_EQ(video.frames(), 90u);
  // The video-rate frames are the normalised analysis frames, interpolated.
  EXPECT_NEAR(at(video, 3, kLogEnergy), at(raw, 10, kLogEnergy), 1e-5);
}

TEST(Features, ConstantDimensionsAreOnlyCentred) {
  FeatureTrack track;
  track.rate = 100;
  track.values.assign(10 * kFeatureDims, 3.0f);
  for (size_t t = 0; t < 10; ++t) track.values[t * kFeatureDims] = static_cast<float>(t);
  normalize(track);
  EXPECT_EQ(at(track, 4, 1), 0.0f);
  EXPECT_NEAR(at(track, 0, 0), -4.5 / std::sqrt(8.25), 1e-6);
}

TEST(Features, ResamplingInterpolatesLinearlyAtFrameInstants) {
  FeatureTrack track;
  track.rate = 100;
  for (size_t i = 0; i < 101; ++i)
    for (size_t d = 0; d < kFeatureDims; ++d)
      track.values.push_back(static_cast<float>(i * i) * static_cast<float>(d + 1));
  FeatureTrack out = resample_track(track, Clock(30, 100, 100));
  ASSERT_EQ(out.frames(), 30u);
  for (size_t t = 0; t < 30; ++t) {
    double position = t * 100.0 / 30;
    auto i = static_cast<size_t>(position);
    double w = position - static_cast<double>(i);
    double expected =
        (1 - w) * static_cast<double>(i * i) + w * static_cast<double>((i + 1) * (i + 1));
    EXPECT_NEAR(at(out, t, 0), expected, 1e-3 * (1 + expected)) << t;
    EXPECT_NEAR(at(out, t, 28), 29 * expected, 29e-3 * (1 + expected)) << t;
  }
  // Frames past the end of the source hold its last frame.
  FeatureTrack longer = resample_track(track, Clock(30, 100, 110));
  EXPECT_EQ(at(longer, 32, 0), 100.0f * 100.0f);
}

}  // namespace
}  // namespace vkg::audio
