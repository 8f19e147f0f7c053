#include "audio/onsets.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>

#include "audio/analysis.h"
#include "audio/framing.h"

namespace vkg::audio {
namespace {

constexpr double kPowerFloor = 1e-10;  // librosa's amin for power_to_db
constexpr double kTopDb = 80;
constexpr int kLag = 1;
// Frames per DFT call: enough rows for cv::dft to amortise its setup, few enough that a block
// (rows x fft complex values) stays a few MB.
constexpr int kOnsetBlockFrames = 128;

void check_options(const OnsetOptions& o) {
  if (o.hop <= 0 || o.fft <= 1 || o.mels <= 0)
    throw std::invalid_argument("onsets: hop and mels must be positive and fft at least 2");
  for (double s : {o.pre_max, o.post_max, o.pre_avg, o.post_avg, o.wait, o.delta})
    if (!(s >= 0) || !std::isfinite(s))
      throw std::invalid_argument("onsets: peak-picking windows and delta must be >= 0");
}

void check_finite(std::span<const float> samples) {
  for (size_t i = 0; i < samples.size(); ++i)
    if (!std::isfinite(samples[i]))
      throw std::invalid_argument("onsets: sample " + std::to_string(i) + " is not finite");
}

// Slaney's mel scale (librosa's default, htk=False): 200/3 Hz per mel up to 1 kHz (15 mel),
// then 27 mel per factor 6.4 in frequency.
constexpr double kHzPerMel = 200.0 / 3;
constexpr double kLogStartHz = 1000;
constexpr double kLogStartMel = kLogStartHz / kHzPerMel;

double log_step() {
  return std::log(6.4) / 27;
}
double slaney_mel(double hz) {
  if (hz < kLogStartHz) return hz / kHzPerMel;
  return kLogStartMel + std::log(hz / kLogStartHz) / log_step();
}
double slaney_hz(double mel) {
  if (mel < kLogStartMel) return mel * kHzPerMel;
  return kLogStartHz * std::exp(log_step() * (mel - kLogStartMel));
}

// A triangular mel filter, stored from its first non-zero DFT bin.
struct Band {
  int first_bin = 0;
  std::vector<float> weights;
};

// librosa.filters.mel(sr, n_fft, n_mels) with fmin 0, fmax sr/2, norm "slaney": band b rises
// from edge b to edge b+1 and falls to edge b+2, edges evenly spaced in mel; its height
// 2 / (edge[b+2] - edge[b]) Hz gives every triangle unit area in Hz, so wide high bands do
// not outweigh narrow low ones.
std::vector<Band> mel_bands(int fft, int mels) {
  const int bins = fft / 2 + 1;
  const double top_mel = slaney_mel(kSpeechRate / 2.0);
  std::vector<double> edge(static_cast<size_t>(mels) + 2);
  for (size_t i = 0; i < edge.size(); ++i)
    edge[i] = slaney_hz(top_mel * static_cast<double>(i) / static_cast<double>(mels + 1));

  std::vector<Band> bands(static_cast<size_t>(mels));
  for (size_t b = 0; b < bands.size(); ++b) {
    const double left = edge[b], centre = edge[b + 1], right = edge[b + 2];
    const double height = 2 / (right - left);
    Band& band = bands[b];
    band.first_bin = bins;
    for (int k = 0; k < bins; ++k) {
      const double hz = static_cast<double>(k) * kSpeechRate / fft;
      const double w = std::min((hz - left) / (centre - left), (right - hz) / (right - centre));
      if (w <= 0) {
        if (!band.weights.empty()) break;
        continue;
      }
      if (band.weights.empty()) band.first_bin = k;
      band.weights.push_back(static_cast<float>(w * height));
    }
  }
  return bands;
}

// scipy's "hann" with fftbins=True, the window librosa's STFT uses: periodic (one period of
// the cosine over n samples rather than n - 1), as suits a window that is hopped.
std::vector<float> periodic_hann(int n) {
  std::vector<float> w(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    w[static_cast<size_t>(i)] =
        static_cast<float>(0.5 - 0.5 * std::cos(2 * std::numbers::pi * i / n));
  return w;
}

float band_db(const Band& band, const cv::Vec2f* spectrum) {
  double power = 0;
  for (size_t i = 0; i < band.weights.size(); ++i) {
    const cv::Vec2f& x = spectrum[band.first_bin + static_cast<int>(i)];
    power += band.weights[i] * (double{x[0]} * x[0] + double{x[1]} * x[1]);
  }
  return static_cast<float>(10 * std::log10(std::max(power, kPowerFloor)));
}

// The log-power mel spectrogram, frame-major: [frames][mels], in dB, clipped to kTopDb below
// its maximum.
std::vector<float> log_mel_spectrogram(std::span<const float> samples, const OnsetOptions& o,
                                       size_t frames) {
  const std::vector<float> window = periodic_hann(o.fft);
  const std::vector<Band> bands = mel_bands(o.fft, o.mels);
  const auto mels = static_cast<size_t>(o.mels);
  std::vector<float> db(frames * mels);

  cv::Mat rows, spectrum;
  for (size_t first = 0; first < frames; first += kOnsetBlockFrames) {
    const int count = static_cast<int>(std::min<size_t>(kOnsetBlockFrames, frames - first));
    rows.create(count, o.fft, CV_32F);
    for (int r = 0; r < count; ++r) {
      float* row = rows.ptr<float>(r);
      const auto centre = static_cast<int64_t>(first + static_cast<size_t>(r)) * o.hop;
      copy_window(samples, centre - o.fft / 2, std::span<float>(row, static_cast<size_t>(o.fft)));
      for (int i = 0; i < o.fft; ++i) row[i] *= window[static_cast<size_t>(i)];
    }
    cv::dft(rows, spectrum, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
    for (int r = 0; r < count; ++r) {
      float* out = db.data() + (first + static_cast<size_t>(r)) * mels;
      for (size_t b = 0; b < mels; ++b) out[b] = band_db(bands[b], spectrum.ptr<cv::Vec2f>(r));
    }
  }

  const float floor_db = *std::max_element(db.begin(), db.end()) - static_cast<float>(kTopDb);
  for (float& v : db) v = std::max(v, floor_db);
  return db;
}

// Mean rise over bands from frame t - kLag to t.
double flux(const std::vector<float>& db, size_t mels, size_t t) {
  const float* now = db.data() + t * mels;
  const float* before = db.data() + (t - kLag) * mels;
  double sum = 0;
  for (size_t b = 0; b < mels; ++b) sum += std::max(0.0f, now[b] - before[b]);
  return sum / static_cast<double>(mels);
}

// Whole frames for a duration, as librosa's `seconds * sr // hop`.
int64_t to_frames(double seconds, int hop) {
  return static_cast<int64_t>(std::floor(seconds * kSpeechRate / hop));
}

struct PeakWindows {
  int64_t pre_max, post_max, pre_avg, post_avg, wait;
  double delta;
};

PeakWindows peak_windows(const OnsetOptions& o) {
  return {to_frames(o.pre_max, o.hop), to_frames(o.post_max, o.hop) + 1,
          to_frames(o.pre_avg, o.hop), to_frames(o.post_avg, o.hop) + 1,
          to_frames(o.wait, o.hop),    o.delta};
}

// Mean and max of x[begin, end), the window cut to the clip.
double window_mean(const std::vector<double>& x, int64_t begin, int64_t end) {
  begin = std::max<int64_t>(0, begin), end = std::min(static_cast<int64_t>(x.size()), end);
  double sum = 0;
  for (int64_t i = begin; i < end; ++i) sum += x[static_cast<size_t>(i)];
  return sum / static_cast<double>(end - begin);
}
double window_max(const std::vector<double>& x, int64_t begin, int64_t end) {
  begin = std::max<int64_t>(0, begin), end = std::min(static_cast<int64_t>(x.size()), end);
  return *std::max_element(x.begin() + begin, x.begin() + end);
}

// librosa.util.peak_pick: greedy from the start, so after an onset the next `wait` frames are
// skipped whatever they hold.
std::vector<int64_t> pick_peaks(const std::vector<double>& x, const PeakWindows& p) {
  std::vector<int64_t> peaks;
  for (int64_t n = 0; n < static_cast<int64_t>(x.size());) {
    const double v = x[static_cast<size_t>(n)];
    if (v == window_max(x, n - p.pre_max, n + p.post_max) &&
        v >= window_mean(x, n - p.pre_avg, n + p.post_avg) + p.delta) {
      peaks.push_back(n);
      n += p.wait + 1;
    } else {
      ++n;
    }
  }
  return peaks;
}

}  // namespace

std::vector<double> onset_strength(std::span<const float> samples_16k,
                                   const OnsetOptions& options) {
  check_options(options);
  check_finite(samples_16k);
  if (samples_16k.empty()) return {};
  const size_t frames = samples_16k.size() / static_cast<size_t>(options.hop) + 1;
  const auto mels = static_cast<size_t>(options.mels);
  const std::vector<float> db = log_mel_spectrogram(samples_16k, options, frames);

  // envelope[k] = flux(k - shift + kLag): librosa's front padding (see the header).
  const size_t shift = kLag + static_cast<size_t>(options.fft / (2 * options.hop));
  std::vector<double> envelope(frames, 0.0);
  for (size_t k = shift; k < frames; ++k) envelope[k] = flux(db, mels, k - shift + kLag);
  return envelope;
}

std::vector<double> waveform_onsets(std::span<const float> samples_16k,
                                    const OnsetOptions& options) {
  std::vector<double> x = onset_strength(samples_16k, options);
  if (x.empty()) return {};
  const double low = *std::min_element(x.begin(), x.end());
  const double high = *std::max_element(x.begin(), x.end()) - low;
  if (!(high > 0)) return {};  // flat: silence or a signal that never changes
  for (double& v : x) v = (v - low) / high;

  std::vector<double> times;
  for (int64_t frame : pick_peaks(x, peak_windows(options)))
    times.push_back(static_cast<double>(frame) * options.hop / kSpeechRate);
  return times;
}

}  // namespace vkg::audio
