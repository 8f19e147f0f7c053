#pragma once
// Reading speech from any file libsndfile understands (WAV, FLAC, OGG/Vorbis, ...), at its
// own sample rate, mixed down to one channel.
#include <filesystem>
#include <vector>

namespace vkg::audio {

struct Audio {
  std::vector<float> samples;  // mono, full scale is [-1, 1]
  int sample_rate = 0;
  int channels = 0;  // of the file, before the mixdown

  double duration() const { return static_cast<double>(samples.size()) / sample_rate; }
};

// Channels are averaged, so a stereo file with equal channels reads as that channel.
// Throws naming the file when it is missing, empty, not audio, truncated, holds no samples
// or holds non-finite samples.
Audio decode(const std::filesystem::path& path);

// Peak amplitude below -80 dBFS: no speech to be found, only the recording's noise floor.
bool is_silent(const Audio& audio);

}  // namespace vkg::audio
