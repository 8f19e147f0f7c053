// 16-bit PCM WAV writing: exact header bytes, a round trip through the decoder, clipping.
#include "audio/write_wav.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "audio/decode.h"
#include "io/atomic_file.h"
#include "tests/audio/signals.h"

namespace vkg::audio {
namespace {

uint32_t u32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | uint8_t(b[at + size_t(i)]);
  return v;
}
uint16_t u16(const std::string& b, size_t at) {
  return uint16_t(uint8_t(b[at]) | (uint8_t(b[at + 1]) << 8));
}

TEST(WriteWav, HeaderIsCanonicalPcm16Mono) {
  const auto path = testing::temp_dir() / "header.wav";
  write_wav(path, std::vector<float>(100, 0.25f), 22050);
  const std::string b = io::read_file(path);
  ASSERT_EQ(b.size(), 44u + 200u);
  EXPECT_EQ(b.substr(0, 4), "RIFF");
  EXPECT_EQ(u32(b, 4), 36u + 200u);
  EXPECT_EQ(b.substr(8, 8), "WAVEfmt ");
  EXPECT_EQ(u32(b, 16), 16u);
  EXPECT_EQ(u16(b, 20), 1);  // PCM
  EXPECT_EQ(u16(b, 22), 1);  // mono
  EXPECT_EQ(u32(b, 24), 22050u);
  EXPECT_EQ(u32(b, 28), 44100u);
  EXPECT_EQ(u16(b, 32), 2);
  EXPECT_EQ(u16(b, 34), 16);
  EXPECT_EQ(b.substr(36, 4), "data");
  EXPECT_EQ(u32(b, 40), 200u);
  EXPECT_EQ(int16_t(u16(b, 44)), int16_t(std::lround(0.25 * 32767)));
}

TEST(WriteWav, RoundTripsThroughTheDecoderAndClips) {
  const auto path = testing::temp_dir() / "tone.wav";
  std::vector<float> x = testing::sample(testing::tone(440, 0.5), 16000, 0.5);
  x.push_back(3.0f);  // clipped to full scale
  x.push_back(-3.0f);
  x.push_back(std::numeric_limits<float>::quiet_NaN());  // written as silence
  write_wav(path, x, 16000);
  const Audio a = decode(path);
  ASSERT_EQ(a.samples.size(), x.size());
  EXPECT_EQ(a.sample_rate, 16000);
  for (size_t i = 0; i + 3 < x.size(); ++i) ASSERT_NEAR(a.samples[i], x[i], 1.0 / 32767);
  EXPECT_NEAR(a.samples[x.size() - 3], 1.0f, 1e-4);
  EXPECT_NEAR(a.samples[x.size() - 2], -1.0f, 1e-4);
  EXPECT_EQ(a.samples.back(), 0.0f);
}

TEST(WriteWav, RejectsABadRate) {
  EXPECT_THROW(write_wav(testing::temp_dir() / "bad.wav", std::vector<float>(4), 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace vkg::audio
