#include "tests/audio/signals.h"

#include <sndfile.h>
#include <unistd.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace vkg::audio::testing {

std::vector<float> sample(const Signal& signal, int rate, double seconds) {
  auto count = static_cast<size_t>(std::llround(seconds * rate));
  std::vector<float> out(count);
  for (size_t i = 0; i < count; ++i)
    out[i] = static_cast<float>(signal(static_cast<double>(i) / rate));
  return out;
}

Signal tone(double hz, double amplitude) {
  return [=](double t) { return amplitude * std::sin(2 * std::numbers::pi * hz * t); };
}

Signal log_chirp(double from_hz, double to_hz, double seconds, double amplitude) {
  const double k = std::log(to_hz / from_hz) / seconds;
  return [=](double t) {
    double phase = 2 * std::numbers::pi * from_hz * (std::exp(k * t) - 1) / k;
    return amplitude * std::sin(phase);
  };
}

Signal harmonics(double f0, double max_hz, double amplitude) {
  return [=](double t) {
    double sum = 0;
    for (int h = 1; h * f0 <= max_hz; ++h)
      sum += std::sin(2 * std::numbers::pi * h * f0 * t + 0.3 * h) / h;
    return amplitude * sum / 2;
  };
}

std::vector<float> noise(size_t count, double amplitude, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  std::vector<float> out(count);
  for (float& v : out) v = static_cast<float>(u(rng));
  return out;
}

namespace {

struct TempDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("vkg_audio_test_" + std::to_string(::getpid()));
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

std::filesystem::path temp_dir() {
  static TempDir dir;
  return dir.path;
}

void write_audio(const std::filesystem::path& path, std::span<const float> interleaved, int rate,
                 int channels, int format) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format == 0 ? SF_FORMAT_WAV | SF_FORMAT_FLOAT : format;
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  if (!file) throw std::runtime_error(path.string() + ": " + sf_strerror(nullptr));
  sf_count_t frames = static_cast<sf_count_t>(interleaved.size()) / channels;
  sf_count_t written = sf_writef_float(file, interleaved.data(), frames);
  sf_close(file);
  if (written != frames) throw std::runtime_error(path.string() + ": short write");
}

}  // namespace vkg::audio::testing
