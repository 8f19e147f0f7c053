#include "audio/analysis.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "audio/framing.h"
#include "audio/pitch.h"

namespace vkg::audio {
namespace {

constexpr int kWindow = 400;  // 25 ms
constexpr int kFftSize = 512;
constexpr int kBins = kFftSize / 2 + 1;
constexpr int kMelBands = 40;
constexpr double kLowHz = 20;
constexpr double kHighHz = 7600;
constexpr float kPreEmphasis = 0.97f;
// Band energies are scaled so that white noise of variance s puts s in every bin; 1e-9 is
// about what 16-bit quantisation noise leaves in a band.
constexpr double kMelFloor = 1e-9;
constexpr double kEnergyFloor = 1e-10;
constexpr int kBlockFrames = 256;

double hz_to_mel(double hz) {
  return 2595 * std::log10(1 + hz / 700);
}
double mel_to_hz(double mel) {
  return 700 * (std::pow(10, mel / 2595) - 1);
}

struct Filter {
  int first_bin = 0;
  std::vector<float> weights;
};

struct Tables {
  std::array<float, kWindow> window;
  double window_power = 0;  // sum of squared window values
  std::vector<Filter> filters;
  std::vector<float> dct;  // [kMfccCount, kMelBands]

  Tables() {
    for (int i = 0; i < kWindow; ++i) {
      window[i] =
          static_cast<float>(0.54 - 0.46 * std::cos(2 * std::numbers::pi * i / (kWindow - 1)));
      window_power += double{window[i]} * window[i];
    }
    const double low = hz_to_mel(kLowHz), high = hz_to_mel(kHighHz);
    const double step = (high - low) / (kMelBands + 1);
    for (int b = 0; b < kMelBands; ++b) {
      const double left = mel_to_hz(low + b * step);
      const double centre = mel_to_hz(low + (b + 1) * step);
      const double right = mel_to_hz(low + (b + 2) * step);
      Filter f;
      f.first_bin = static_cast<int>(std::ceil(left * kFftSize / kSpeechRate));
      for (int k = f.first_bin; k < kBins; ++k) {
        double hz = static_cast<double>(k) * kSpeechRate / kFftSize;
        if (hz >= right) break;
        double w = hz <= centre ? (hz - left) / (centre - left) : (right - hz) / (right - centre);
        f.weights.push_back(static_cast<float>(std::max(0.0, w)));
      }
      filters.push_back(std::move(f));
    }
    dct.resize(kMfccCount * kMelBands);
    for (size_t c = 0; c < kMfccCount; ++c)
      for (int m = 0; m < kMelBands; ++m)
        dct[c * kMelBands + m] = static_cast<float>(
            std::sqrt(2.0 / kMelBands) *
            std::cos(std::numbers::pi * static_cast<double>(c + 1) * (m + 0.5) / kMelBands));
  }
};

const Tables& tables() {
  static const Tables instance;
  return instance;
}

void cepstra(const cv::Vec2f* spectrum, float* out) {
  const Tables& t = tables();
  double log_mel[kMelBands];
  for (int b = 0; b < kMelBands; ++b) {
    const Filter& f = t.filters[b];
    double energy = 0;
    for (size_t i = 0; i < f.weights.size(); ++i) {
      const cv::Vec2f& x = spectrum[f.first_bin + static_cast<int>(i)];
      energy += f.weights[i] * (double{x[0]} * x[0] + double{x[1]} * x[1]);
    }
    log_mel[b] = std::log(std::max(energy / t.window_power, kMelFloor));
  }
  for (size_t c = 0; c < kMfccCount; ++c) {
    double sum = 0;
    for (int m = 0; m < kMelBands; ++m) sum += t.dct[c * kMelBands + m] * log_mel[m];
    out[c] = static_cast<float>(sum);
  }
}

float log_energy(std::span<const float> speech, int64_t begin) {
  std::array<float, kWindow> x;
  copy_window(speech, begin, x);
  double sum = 0;
  for (float v : x) sum += double{v} * v;
  return static_cast<float>(std::log(std::max(sum / kWindow, kEnergyFloor)));
}

}  // namespace

FeatureTrack analyze_speech(std::span<const float> speech) {
  const Tables& t = tables();
  const size_t frames = speech.size() / kHop + 1;
  FeatureTrack track;
  track.rate = kAnalysisRate;
  track.values.assign(frames * kFeatureDims, 0.0f);

  std::vector<float> emphasised(speech.size());
  for (size_t i = 0; i < speech.size(); ++i)
    emphasised[i] = speech[i] - (i > 0 ? kPreEmphasis * speech[i - 1] : 0.0f);

  cv::Mat windows, spectrum;
  for (size_t first = 0; first < frames; first += kBlockFrames) {
    const int rows = static_cast<int>(std::min<size_t>(kBlockFrames, frames - first));
    windows = cv::Mat::zeros(rows, kFftSize, CV_32F);
    for (int r = 0; r < rows; ++r) {
      float* row = windows.ptr<float>(r);
      int64_t begin = static_cast<int64_t>(first + r) * kHop - kWindow / 2;
      copy_window(emphasised, begin, std::span<float>(row, kWindow));
      for (int i = 0; i < kWindow; ++i) row[i] *= t.window[i];
    }
    cv::dft(windows, spectrum, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
    for (int r = 0; r < rows; ++r) {
      const size_t j = first + r;
      float* out = track.values.data() + j * kFeatureDims;
      cepstra(spectrum.ptr<cv::Vec2f>(r), out);
      out[kLogEnergy] = log_energy(speech, static_cast<int64_t>(j) * kHop - kWindow / 2);
    }
  }

  std::vector<PitchFrame> pitch = track_pitch(speech, frames, kHop);
  for (size_t j = 0; j < frames; ++j) {
    track.values[j * kFeatureDims + kLogPitch] = pitch[j].log_pitch;
    track.values[j * kFeatureDims + kVoicing] = pitch[j].voicing;
  }
  return track;
}

}  // namespace vkg::audio
