#include "audio/decode.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <fstream>

#include "io/atomic_file.h"
#include "tests/audio/signals.h"

namespace vkg::audio {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string expect_decode_error(const fs::path& path) {
  try {
    decode(path);
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
    return e.what();
  }
  ADD_FAILURE() << "decoding " << path << " did not fail";
  return {};
}

TEST(Decode, FloatWavIsExact) {
  auto x = testing::sample(testing::tone(440, 0.7), 22050, 0.5);
  auto path = testing::temp_dir() / "float.wav";
  testing::write_audio(path, x, 22050, 1);
  Audio a = decode(path);
  EXPECT_EQ(a.sample_rate, 22050);
  EXPECT_EQ(a.channels, 1);
  EXPECT_EQ(a.samples, x);
  EXPECT_DOUBLE_EQ(a.duration(), x.size() / 22050.0);
}

TEST(Decode, PcmFormatsAreScaledToFullScale) {
  auto x = testing::sample(testing::tone(300, 0.9), 16000, 0.25);
  struct Case {
    const char* name;
    int format;
    double tolerance;
  };
  // Two steps of the integer format: libsndfile writes with 2^(b-1) - 1 and reads with 2^(b-1).
  for (Case c : {Case{"pcm16.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 2.0 / 32768},
                 Case{"pcm24.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_24, 2.0 / (1 << 23)},
                 Case{"pcm16.aiff", SF_FORMAT_AIFF | SF_FORMAT_PCM_16, 2.0 / 32768}}) {
    SCOPED_TRACE(c.name);
    auto path = testing::temp_dir() / c.name;
    testing::write_audio(path, x, 16000, 1, c.format);
    Audio a = decode(path);
    ASSERT_EQ(a.samples.size(), x.size());
    for (size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(a.samples[i], x[i], c.tolerance) << i;
  }
}

TEST(Decode, OggVorbisIsCloseToTheOriginal) {
  auto x = testing::sample(testing::harmonics(180, 4000, 0.5), 48000, 1.0);
  auto path = testing::temp_dir() / "speech.ogg";
  testing::write_audio(path, x, 48000, 1, SF_FORMAT_OGG | SF_FORMAT_VORBIS);
  Audio a = decode(path);
  EXPECT_EQ(a.sample_rate, 48000);
  ASSERT_EQ(a.samples.size(), x.size());
  double err = 0, sig = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    err += std::pow(double{a.samples[i]} - x[i], 2);
    sig += double{x[i]} * x[i];
  }
  EXPECT_LT(err / sig, 1e-2);  // lossy, but better than 20 dB SNR
}

TEST(Decode, ChannelsAreAveraged) {
  auto left = testing::sample(testing::tone(200, 0.6), 44100, 0.3);
  auto right = testing::sample(testing::tone(3000, 0.3), 44100, 0.3);
  std::vector<float> stereo;
  for (size_t i = 0; i < left.size(); ++i) stereo.insert(stereo.end(), {left[i], right[i]});
  auto path = testing::temp_dir() / "stereo.wav";
  testing::write_audio(path, stereo, 44100, 2);
  Audio a = decode(path);
  EXPECT_EQ(a.channels, 2);
  ASSERT_EQ(a.samples.size(), left.size());
  for (size_t i = 0; i < left.size(); ++i) ASSERT_FLOAT_EQ(a.samples[i], (left[i] + right[i]) / 2);
}

TEST(Decode, MissingFile) {
  EXPECT_THAT(expect_decode_error(testing::temp_dir() / "nothing-here.wav"),
              HasSubstr("no such file"));
}

TEST(Decode, ZeroLengthFile) {
  auto path = testing::temp_dir() / "zero.wav";
  write_bytes(path, "");
  EXPECT_THAT(expect_decode_error(path), HasSubstr("empty"));
}

TEST(Decode, TextFileNamedWav) {
  auto path = testing::temp_dir() / "notes.wav";
  write_bytes(path, "These are meeting notes, not audio.\n");
  EXPECT_THAT(expect_decode_error(path), HasSubstr("not a readable audio file"));
}

TEST(Decode, TruncatedHeader) {
  auto x = testing::sample(testing::tone(440, 0.5), 16000, 0.1);
  auto path = testing::temp_dir() / "header.wav";
  testing::write_audio(path, x, 16000, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  write_bytes(path, io::read_file(path).substr(0, 30));
  EXPECT_THAT(expect_decode_error(path), HasSubstr("not a readable audio file"));
}

TEST(Decode, TruncatedWavData) {
  auto x = testing::sample(testing::tone(440, 0.5), 16000, 1.0);
  auto path = testing::temp_dir() / "cut.wav";
  testing::write_audio(path, x, 16000, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  std::string bytes = io::read_file(path);
  write_bytes(path, bytes.substr(0, bytes.size() / 2));
  EXPECT_THAT(expect_decode_error(path), AllOf(HasSubstr("truncated"), HasSubstr("32000 bytes")));
}

TEST(Decode, TruncatedFlac) {
  auto x = testing::noise(48000, 0.5, 7);
  auto path = testing::temp_dir() / "cut.flac";
  testing::write_audio(path, x, 48000, 1, SF_FORMAT_FLAC | SF_FORMAT_PCM_16);
  std::string bytes = io::read_file(path);
  write_bytes(path, bytes.substr(0, bytes.size() / 2));
  EXPECT_THAT(expect_decode_error(path), HasSubstr("truncated"));
}

TEST(Decode, FileWithoutSamples) {
  auto path = testing::temp_dir() / "nosamples.wav";
  testing::write_audio(path, {}, 16000, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  EXPECT_THAT(expect_decode_error(path), HasSubstr("no audio samples"));
}

TEST(Decode, NonFiniteSamples) {
  std::vector<float> x(100, 0.1f);
  x[42] = NAN;
  auto path = testing::temp_dir() / "nan.wav";
  testing::write_audio(path, x, 16000, 1);
  EXPECT_THAT(expect_decode_error(path), HasSubstr("non-finite sample at index 42"));
}

TEST(Decode, SilenceIsBelowMinus80Dbfs) {
  Audio a{std::vector<float>(1000, 0.0f), 16000, 1};
  EXPECT_TRUE(is_silent(a));
  a.samples[500] = 5e-5f;  // -86 dBFS
  EXPECT_TRUE(is_silent(a));
  a.samples[500] = -2e-4f;  // -74 dBFS
  EXPECT_FALSE(is_silent(a));
}

}  // namespace
}  // namespace vkg::audio
