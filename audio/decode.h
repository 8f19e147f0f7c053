#pragma once
// Reading speech from any file libsndfile understands (WAV, FLAC, OGG/Vorbis, ...), at its
// own sample rate, mixed down to one channel.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace vkg::audio {

struct Audio {
  std::vector<float> samples;  // mono, full scale is [-1, 1]
  int sample_rate = 0;
  int channels = 0;  // of the file, before the mixdown

  double duration() const { return static_cast<double>(samples.size()) / sample_rate; }
};

// What the header says, without decoding: for cheap checks before the work.
// Speech needs the 300-3400 Hz band, so below 4 kHz there is nothing to analyse or hear;
// the upper bound is past any audio format's (a header gone wrong).
inline constexpr int kMinSpeechSampleRate = 4000;
inline constexpr int kMaxSpeechSampleRate = 1000000;

struct AudioInfo {
  int sample_rate = 0;
  int channels = 0;
  int64_t frames = -1;  // -1 when the format does not say
};
// Throws naming the file when it is missing, not a regular file, empty or not audio.
AudioInfo probe(const std::filesystem::path& path);

// From the header: a sample rate outside the two bounds above is a vkg::InputError naming the
// file (a 1 Hz file of 100 samples would otherwise be 100 s of video).
void require_speech_sample_rate(const std::filesystem::path& path);

// Samples beyond this many times full scale are refused: they are not speech but a broken
// float file, and their squares overflow float32 in the analysis.
inline constexpr float kMaxSampleMagnitude = 1000.0f;

// More samples than this (about 3 h at 48 kHz, 2 GiB of float32) are refused rather than
// decoded: a few kilobytes of FLAC can claim, or even hold, far more.
inline constexpr int64_t kMaxSamples = int64_t{1} << 29;

// Channels are averaged, so a stereo file with equal channels reads as that channel.
// Throws naming the file when it is missing, empty, not audio, truncated, holds no samples
// or holds non-finite samples or samples beyond kMaxSampleMagnitude.
Audio decode(const std::filesystem::path& path, int64_t max_samples = kMaxSamples);

// Peak amplitude below -80 dBFS: no speech to be found, only the recording's noise floor.
bool is_silent(const Audio& audio);

}  // namespace vkg::audio
