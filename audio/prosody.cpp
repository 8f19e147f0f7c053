#include "audio/prosody.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "audio/analysis.h"

namespace vkg::audio {
namespace {

// The constants of the definitions in prosody.h.
constexpr double kDbPerNeper = 10 / std::numbers::ln10;  // dB of a power per unit of ln
constexpr double kRangeDb = 40;
constexpr double kReferencePercentile = 0.95;
constexpr double kQuietestReference = -60 / kDbPerNeper;  // -60 dBFS in ln units
constexpr double kSmoothingSeconds = 0.020;
constexpr int kRiseHalfSpan = 2;  // frames each side of the rise r(j)
constexpr double kMinRise = 0.1;
constexpr double kMinOnsetGap = 0.100;
constexpr double kNucleusSeconds = 0.150;
constexpr double kMinNucleus = 0.4;
constexpr double kPitchWeight = 0.5;
constexpr double kMinStressedNucleus = 0.6;
constexpr double kMinStressGap = 0.250;
constexpr double kVoicedThreshold = 0.5;
constexpr double kVoicedLoudness = 0.3;
constexpr double kMinAccentOctaves = 0.08;
constexpr double kAccentHalfSpan = 0.200;
constexpr double kMinAccentGap = 0.300;
constexpr double kPauseLoudness = 0.2;
constexpr double kMinPause = 0.150;

double percentile(std::vector<float> values, double q) {
  if (values.empty()) return 0;
  const auto at = static_cast<size_t>(std::lround(q * double(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + long(at), values.end());
  return values[at];
}

std::vector<float> gaussian_smooth(const std::vector<float>& x, double sigma_frames) {
  const int radius = int(std::ceil(3 * sigma_frames));
  std::vector<double> kernel(size_t(2 * radius + 1));
  for (int k = -radius; k <= radius; ++k) {
    const int at = k + radius;
    kernel[size_t(at)] = std::exp(-0.5 * k * k / (sigma_frames * sigma_frames));
  }
  const int n = int(x.size());
  std::vector<float> out(x.size());
  for (int i = 0; i < n; ++i) {
    double sum = 0, weight = 0;
    for (int k = -radius; k <= radius; ++k) {
      const int j = i + k;
      if (j < 0 || j >= n) continue;  // renormalised at the ends instead of padding
      const double w = kernel[size_t(k) + size_t(radius)];
      sum += w * x[size_t(j)];
      weight += w;
    }
    out[size_t(i)] = float(sum / weight);
  }
  return out;
}

// Events in time order, thinned so that no two are closer than `gap` seconds: of two that
// are, the stronger stays (by `score`).
template <typename Score>
std::vector<ProsodyEvent> thin(const std::vector<ProsodyEvent>& events, double gap, Score score) {
  std::vector<ProsodyEvent> kept;
  std::vector<double> kept_score;
  for (const ProsodyEvent& e : events) {
    const double s = score(e);
    if (!kept.empty() && e.time - kept.back().time < gap) {
      if (s > kept_score.back()) {
        kept.back() = e;
        kept_score.back() = s;
      }
      continue;
    }
    kept.push_back(e);
    kept_score.push_back(s);
  }
  return kept;
}

}  // namespace

bool Prosody::in_pause(double t, double min_duration) const {
  for (const Pause& p : pauses)
    if (p.duration() >= min_duration && t >= p.begin && t < p.end) return true;
  return false;
}

Prosody analyze_prosody(const FeatureTrack& track, double duration) {
  if (track.frames() == 0) throw std::invalid_argument("prosody of an empty feature track");
  if (track.rate != kAnalysisRate)
    throw std::invalid_argument("prosody needs the analysis rate of " +
                                std::to_string(kAnalysisRate) + " frames/s, got " +
                                std::to_string(track.rate));
  const int n = int(track.frames());
  Prosody p;
  p.rate = track.rate;
  p.duration = duration;
  std::vector<float> energy(static_cast<size_t>(n));
  p.log_pitch.resize(size_t(n));
  p.voicing.resize(size_t(n));
  for (int j = 0; j < n; ++j) {
    energy[size_t(j)] = track.row(size_t(j))[kLogEnergy];
    p.log_pitch[size_t(j)] = track.row(size_t(j))[kLogPitch];
    p.voicing[size_t(j)] = track.row(size_t(j))[kVoicing];
  }

  const double reference = std::max(percentile(energy, kReferencePercentile), kQuietestReference);
  std::vector<float> raw(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const double db = (energy[size_t(j)] - reference) * kDbPerNeper;
    raw[size_t(j)] = float(std::clamp(1 + db / kRangeDb, 0.0, 1.0));
  }
  p.loudness = gaussian_smooth(raw, kSmoothingSeconds * p.rate);
  const auto& L = p.loudness;
  auto at = [&](int j) { return double(L[size_t(std::clamp(j, 0, n - 1))]); };
  auto voiced = [&](int j) {
    return p.voicing[size_t(j)] >= kVoicedThreshold && L[size_t(j)] >= kVoicedLoudness;
  };

  std::vector<float> voiced_pitch;
  for (int j = 0; j < n; ++j)
    if (voiced(j)) voiced_pitch.push_back(p.log_pitch[size_t(j)]);
  const double median_pitch = percentile(voiced_pitch, 0.5);

  // Onsets: steepest rises followed by a syllable nucleus.
  const int nucleus_frames = int(std::lround(kNucleusSeconds * p.rate));
  std::vector<ProsodyEvent> candidates;
  std::vector<int> nucleus_at;
  auto rise = [&](int j) { return at(j + kRiseHalfSpan) - at(j - kRiseHalfSpan); };
  for (int j = 0; j < n; ++j) {
    const double r = rise(j);
    if (r < kMinRise || r < rise(j - 1) || r <= rise(j + 1)) continue;
    int peak = j;
    for (int k = j; k <= std::min(n - 1, j + nucleus_frames); ++k)
      if (L[size_t(k)] > L[size_t(peak)]) peak = k;
    if (L[size_t(peak)] < kMinNucleus) continue;
    candidates.push_back({j / p.rate, L[size_t(peak)]});
  }
  p.onsets = thin(candidates, kMinOnsetGap, [](const ProsodyEvent& e) { return e.strength; });

  // Stress: loud nuclei, raised by a pitch above the speaker's middle.
  auto prominence = [&](const ProsodyEvent& e) {
    const int j = int(std::lround(e.time * p.rate));
    int peak = j;
    for (int k = j; k <= std::min(n - 1, j + nucleus_frames); ++k)
      if (L[size_t(k)] > L[size_t(peak)]) peak = k;
    const double lift = voiced(peak) ? std::max(0.0, p.log_pitch[size_t(peak)] - median_pitch) : 0;
    return e.strength + kPitchWeight * lift;
  };
  std::vector<float> prominences;
  for (const ProsodyEvent& e : p.onsets) prominences.push_back(float(prominence(e)));
  const double median_prominence = percentile(prominences, 0.5);
  std::vector<ProsodyEvent> strong;
  for (const ProsodyEvent& e : p.onsets)
    if (prominence(e) >= median_prominence && e.strength >= kMinStressedNucleus)
      strong.push_back(e);
  p.stressed = thin(strong, kMinStressGap, prominence);

  // Accents: voiced pitch peaks clearly above the speaker's middle.
  const int accent_span = int(std::lround(kAccentHalfSpan * p.rate));
  std::vector<ProsodyEvent> peaks;
  for (int j = 0; j < n; ++j) {
    if (!voiced(j)) continue;
    const double lift = p.log_pitch[size_t(j)] - median_pitch;
    if (lift < kMinAccentOctaves) continue;
    bool highest = true;
    for (int k = std::max(0, j - accent_span); k <= std::min(n - 1, j + accent_span) && highest;
         ++k) {
      if (k == j || !voiced(k)) continue;
      const float other = p.log_pitch[size_t(k)], here = p.log_pitch[size_t(j)];
      highest = k < j ? other < here : other <= here;
    }
    if (highest) peaks.push_back({j / p.rate, lift});
  }
  p.accents = thin(peaks, kMinAccentGap, [](const ProsodyEvent& e) { return e.strength; });

  // Pauses: long enough runs of quiet frames.
  for (int j = 0; j < n;) {
    if (L[size_t(j)] >= kPauseLoudness) {
      ++j;
      continue;
    }
    int end = j;
    while (end < n && L[size_t(end)] < kPauseLoudness) ++end;
    const double begin_s = j / p.rate;
    const double end_s = end == n ? std::max(duration, (n - 1) / p.rate) : end / p.rate;
    if (end_s - begin_s >= kMinPause) p.pauses.push_back({begin_s, end_s});
    j = end;
  }
  return p;
}

Prosody analyze_prosody(std::span<const float> speech) {
  return analyze_prosody(analyze_speech(speech), double(speech.size()) / kSpeechRate);
}

std::vector<float> on_clock(std::span<const float> series, double rate, const Clock& clock) {
  if (series.empty()) throw std::invalid_argument("on_clock of an empty series");
  const int64_t frames = clock.frames();
  std::vector<float> out(static_cast<size_t>(frames));
  const auto last = double(series.size() - 1);
  for (int64_t t = 0; t < frames; ++t) {
    const double x = std::clamp(clock.time(t) * rate, 0.0, last);
    const auto i = static_cast<size_t>(x);
    const size_t next = std::min(i + 1, series.size() - 1);
    const double w = x - double(i);
    out[size_t(t)] = float((1 - w) * series[i] + w * series[next]);
  }
  return out;
}

std::vector<double> event_times(std::span<const ProsodyEvent> events) {
  std::vector<double> times;
  times.reserve(events.size());
  for (const ProsodyEvent& e : events) times.push_back(e.time);
  return times;
}

}  // namespace vkg::audio
