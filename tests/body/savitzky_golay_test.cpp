// The Savitzky-Golay post-filter: its weights by hand, polynomials kept exactly at the centre
// and at both ends, noise reduced.
#include "body/savitzky_golay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vkg::body {
namespace {

TEST(SavitzkyGolay, Window5Degree2IsTheTextbookKernel) {
  // The centre weights of a quadratic over five points: (-3, 12, 17, 12, -3) / 35.
  const SavitzkyGolay sg(5, 2);
  std::vector<float> impulse(9, 0.0f);
  impulse[4] = 35.0f;
  const std::vector<float> out = sg(impulse, 9, 1);
  const float want[] = {0, 0, -3, 12, 17, 12, -3, 0, 0};
  for (int t = 2; t < 7; ++t) EXPECT_NEAR(out[size_t(t)], want[t], 1e-5) << t;
}

TEST(SavitzkyGolay, PolynomialsUpToTheDegreePassUnchangedEverywhere) {
  const SavitzkyGolay sg(11, 5);
  const uint32_t frames = 40;
  std::vector<float> p(frames * 2);
  for (uint32_t t = 0; t < frames; ++t) {
    const double x = (double(t) - 20) / 20;
    p[2 * t] = float(0.3 - x + 2 * x * x * x - 0.5 * std::pow(x, 5));
    p[2 * t + 1] = float(std::sin(0.1 * t));
  }
  const std::vector<float> out = sg(p, frames, 2);
  for (uint32_t t = 0; t < frames; ++t) {
    EXPECT_NEAR(out[2 * t], p[2 * t], 2e-6) << "degree 5, frame " << t;
    EXPECT_NEAR(out[2 * t + 1], p[2 * t + 1], 1e-4) << "slow sine, frame " << t;
  }
}

TEST(SavitzkyGolay, TakesOutFrameToFrameNoise) {
  const SavitzkyGolay sg(11, 5);
  const uint32_t frames = 300;
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  std::vector<float> x(frames);
  for (float& v : x) v = noise(rng);
  const std::vector<float> y = sg(x, frames, 1);
  auto second_difference = [&](const std::vector<float>& v) {
    double sum = 0;
    for (uint32_t t = 1; t + 1 < frames; ++t) sum += std::abs(v[t + 1] - 2 * v[t] + v[t - 1]);
    return sum;
  };
  EXPECT_LT(second_difference(y), 0.5 * second_difference(x));
}

TEST(SavitzkyGolay, ShortArraysAndBadShapes) {
  const SavitzkyGolay sg;
  const std::vector<float> short_one = {1, 5, 2};
  EXPECT_EQ(sg(short_one, 3, 1), short_one);
  EXPECT_THROW(SavitzkyGolay(10, 3), std::invalid_argument);
  EXPECT_THROW(SavitzkyGolay(5, 5), std::invalid_argument);
  std::vector<float> out(1);
  EXPECT_THROW(sg.filter_frame(short_one, 3, 1, 0, out), std::invalid_argument);
}

}  // namespace
}  // namespace vkg::body
