#include "audio/resample.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/audio/signals.h"

namespace vkg::audio {
namespace {

using testing::Signal;

// The zero padding beyond the clip is a real edge; compare away from it.
constexpr double kEdgeSeconds = 0.02;

double max_interior_error(std::span<const float> got, std::span<const float> want, int rate) {
  auto edge = static_cast<size_t>(kEdgeSeconds * rate);
  double worst = 0;
  for (size_t i = edge; i + edge < std::min(got.size(), want.size()); ++i)
    worst = std::max(worst, std::fabs(double{got[i]} - want[i]));
  return worst;
}

double interior_rms(std::span<const float> x, int rate) {
  auto edge = static_cast<size_t>(kEdgeSeconds * rate);
  double sum = 0;
  size_t n = 0;
  for (size_t i = edge; i + edge < x.size(); ++i, ++n) sum += double{x[i]} * x[i];
  return std::sqrt(sum / static_cast<double>(n));
}

Signal sum_of_tones(std::vector<double> hz) {
  return [hz](double t) {
    double s = 0;
    for (double f : hz)
      s += 0.8 / static_cast<double>(hz.size()) * testing::tone(f, 1)(t + 0.01 * f);
    return s;
  };
}

TEST(Resample, OutputLengthCoversTheInput) {
  std::vector<float> x(44100 + 7, 0.0f);
  EXPECT_EQ(resample(x, 44100, 16000).size(), 16003u);  // ceil(44107 * 160 / 441)
  EXPECT_EQ(resample(x, 16000, 48000).size(), 3u * x.size());
  EXPECT_EQ(resample(std::vector<float>(3), 48000, 16000).size(), 1u);
}

TEST(Resample, SameRateIsTheIdentity) {
  std::vector<float> x = testing::noise(1000, 0.5, 1);
  EXPECT_EQ(resample(x, 16000, 16000), x);
}

// The band-limited signal sampled at the source rate, resampled, must match the same signal
// sampled directly at 16 kHz: the pass band is flat to within 3e-5 of full scale up to 7 kHz.
TEST(Resample, MatchesDirectSamplingInThePassBand) {
  const Signal wide = sum_of_tones({110, 440, 1234.5, 3100, 5000, 6900});
  const Signal narrow = sum_of_tones({110, 440, 1234.5, 3100});
  std::vector<float> want_wide = testing::sample(wide, 16000, 0.5);
  std::vector<float> want_narrow = testing::sample(narrow, 16000, 0.5);
  for (int rate : {22050, 32000, 44100, 48000, 96000}) {
    SCOPED_TRACE(rate);
    auto got = resample(testing::sample(wide, rate, 0.5), rate, 16000);
    EXPECT_LT(max_interior_error(got, want_wide, 16000), 3e-5);
  }
  // 8 kHz and 11.025 kHz sources can only carry the band below their own Nyquist.
  for (int rate : {8000, 11025}) {
    SCOPED_TRACE(rate);
    auto got = resample(testing::sample(narrow, rate, 0.5), rate, 16000);
    EXPECT_LT(max_interior_error(got, want_narrow, 16000), 3e-5);
  }
}

TEST(Resample, UpsamplingMatchesDirectSampling) {
  const Signal s = sum_of_tones({200, 2500, 7000});
  auto got = resample(testing::sample(s, 16000, 0.3), 16000, 44100);
  EXPECT_LT(max_interior_error(got, testing::sample(s, 44100, 0.3), 44100), 3e-5);
}

// 47999 Hz has no small common factor with 16 kHz, so the kernel is not tabulated.
TEST(Resample, CoprimeRatesUseTheSameKernel) {
  const Signal s = sum_of_tones({300, 2000, 6000});
  auto got = resample(testing::sample(s, 47999, 0.1), 47999, 16000);
  EXPECT_LT(max_interior_error(got, testing::sample(s, 16000, 0.1), 16000), 3e-5);
}

// 44101 -> 16000 has 16000 phases: the grid of interpolated phases keeps the same accuracy
// as the exact table of 44100 -> 16000, in the pass band and the stop band.
TEST(Resample, RatesWithoutCommonFactorsKeepTheAccuracy) {
  const Signal s = sum_of_tones({110, 1234.5, 3100, 6900});
  for (int rate : {44101, 96001}) {
    SCOPED_TRACE(rate);
    auto got = resample(testing::sample(s, rate, 0.3), rate, 16000);
    EXPECT_LT(max_interior_error(got, testing::sample(s, 16000, 0.3), 16000), 3e-5);
    auto x = testing::sample(testing::tone(12000, 0.5), rate, 0.3);
    EXPECT_LT(interior_rms(resample(x, rate, 16000), 16000), 1e-5 * interior_rms(x, rate));
  }
}

// Linear interpolation would fold these back into the speech band at about -10 dB.
TEST(Resample, RejectsContentAboveTheNewNyquist) {
  for (double hz : {9000.0, 12000.0, 20000.0}) {
    SCOPED_TRACE(hz);
    auto x = testing::sample(testing::tone(hz, 0.5), 48000, 0.3);
    auto y = resample(x, 48000, 16000);
    EXPECT_LT(interior_rms(y, 16000), 1e-5 * interior_rms(x, 48000));  // -100 dB
  }
}

TEST(Resample, ConstantPassesUnchanged) {
  std::vector<float> x(4410, 0.25f);
  std::vector<float> y = resample(x, 44100, 16000);
  for (size_t i = 200; i < 1400; ++i) EXPECT_NEAR(y[i], 0.25f, 1e-6);
}

TEST(Resample, RejectsNonPositiveRates) {
  std::vector<float> x(10);
  EXPECT_THROW(resample(x, 0, 16000), std::invalid_argument);
  EXPECT_THROW(resample(x, 16000, -1), std::invalid_argument);
}

}  // namespace
}  // namespace vkg::audio
