#pragma once
// Test signals for the audio suites: continuous-time functions sampled at any rate, so the
// same sound can be compared across sample rates, and written to disk with libsndfile.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace vkg::audio::testing {

using Signal = std::function<double(double seconds)>;

std::vector<float> sample(const Signal& signal, int rate, double seconds);

Signal tone(double hz, double amplitude);
// Frequency sweeping exponentially from `from_hz` at t = 0 to `to_hz` at t = `seconds`.
Signal log_chirp(double from_hz, double to_hz, double seconds, double amplitude);
// A voice-like periodic sound: harmonics of f0 up to `max_hz`, falling 6 dB per octave.
Signal harmonics(double f0, double max_hz, double amplitude);
// Deterministic white noise (uniform), the same for a given seed.
std::vector<float> noise(size_t count, double amplitude, uint32_t seed);

// A fresh folder per test binary run, removed at exit.
std::filesystem::path temp_dir();

// `format` is a libsndfile SF_FORMAT_* combination; 0 means 32-bit float WAV.
void write_audio(const std::filesystem::path& path, std::span<const float> interleaved, int rate,
                 int channels, int format = 0);

}  // namespace vkg::audio::testing
