#include "audio/write_wav.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.h"

namespace vkg::audio {
namespace {

void put(std::vector<std::byte>& out, uint32_t value, int bytes) {  // little-endian
  for (int i = 0; i < bytes; ++i) out.push_back(std::byte((value >> (8 * i)) & 0xff));
}
void put(std::vector<std::byte>& out, const char* tag) {
  for (int i = 0; i < 4; ++i) out.push_back(std::byte(tag[i]));
}

}  // namespace

void write_wav(const std::filesystem::path& path, std::span<const float> samples, int sample_rate) {
  if (sample_rate <= 0) throw std::invalid_argument("WAV sample rate must be positive");
  const uint64_t data_bytes = 2 * uint64_t(samples.size());
  if (data_bytes > 0xffffffffull - 36)
    throw std::invalid_argument(path.string() + ": too long for a WAV file");
  std::vector<std::byte> out;
  out.reserve(44 + data_bytes);
  put(out, "RIFF");
  put(out, uint32_t(36 + data_bytes), 4);
  put(out, "WAVE");
  put(out, "fmt ");
  put(out, 16, 4);  // size of the format chunk
  put(out, 1, 2);   // PCM
  put(out, 1, 2);   // mono
  put(out, uint32_t(sample_rate), 4);
  put(out, uint32_t(sample_rate) * 2, 4);  // bytes per second
  put(out, 2, 2);                          // bytes per frame
  put(out, 16, 2);                         // bits per sample
  put(out, "data");
  put(out, uint32_t(data_bytes), 4);
  for (float s : samples) {
    const float clipped = std::isfinite(s) ? std::clamp(s, -1.0f, 1.0f) : 0.0f;
    put(out, uint32_t(uint16_t(int16_t(std::lround(clipped * 32767.0f)))), 2);
  }
  io::write_file_atomic(path, out);
}

}  // namespace vkg::audio
