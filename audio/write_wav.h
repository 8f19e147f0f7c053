#pragma once
// Writing speech as a 16-bit PCM mono WAV file (what every player and the training data
// reader take), atomically: a crash never leaves a half file.
#include <filesystem>
#include <span>

namespace vkg::audio {

// Samples are full scale at [-1, 1]; values beyond are clipped. Same samples -> same bytes.
void write_wav(const std::filesystem::path& path, std::span<const float> samples, int sample_rate);

}  // namespace vkg::audio
