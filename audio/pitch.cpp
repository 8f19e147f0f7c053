#include "audio/pitch.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "audio/analysis.h"
#include "audio/framing.h"

namespace vkg::audio {
namespace {

constexpr int kPitchWindow = 640;    // 40 ms
constexpr int kCentreWindow = 400;   // 25 ms, the spectral window
constexpr int kPitchFftSize = 1024;  // >= window + max lag, so the circular correlation never wraps
constexpr int kMinLag = kSpeechRate / 400;
constexpr int kMaxLag = kSpeechRate / 60 + 1;
constexpr double kReferenceHz = 150;
constexpr float kPitchVoicedThreshold = 0.5f;
// Mean-square level (-70 dBFS) below which correlations and voicing are damped towards zero,
// so that near-silence does not look periodic.
constexpr double kNoiseFloor = 1e-7;
// Among NCCF peaks this close to the best one, the shortest lag wins: a periodic signal also
// correlates at two and three periods, and those must not read as an octave down.
constexpr double kPeakTolerance = 0.05;
constexpr size_t kReach = 2;  // frames either side: 20 ms
constexpr int kPitchBlockFrames = 256;

// Picks the period from one frame's autocorrelation; `x` is the mean-removed window and
// `centre_power` the mean square of the 25 ms around its centre, before the mean removal.
PitchFrame estimate(const float* x, const float* acf, double centre_power) {
  double cum[kPitchWindow + 1];
  cum[0] = 0;
  for (int i = 0; i < kPitchWindow; ++i) cum[i + 1] = cum[i] + double{x[i]} * x[i];
  double nccf[kMaxLag + 2];
  for (int lag = kMinLag - 1; lag <= kMaxLag + 1; ++lag) {
    double head = cum[kPitchWindow - lag];
    double tail = cum[kPitchWindow] - cum[lag];
    double damping = (kPitchWindow - lag) * kNoiseFloor;
    nccf[lag] = acf[lag] / std::sqrt(head * tail + damping * damping);
  }
  int chosen = kMinLag;
  for (int lag = kMinLag; lag <= kMaxLag; ++lag)
    if (nccf[lag] > nccf[chosen]) chosen = lag;
  const double best = nccf[chosen];
  for (int lag = kMinLag; lag <= kMaxLag; ++lag) {
    bool peak = nccf[lag] >= nccf[lag - 1] && nccf[lag] >= nccf[lag + 1];
    if (peak && nccf[lag] >= best - kPeakTolerance) {
      chosen = lag;
      break;
    }
  }
  // A parabola through the peak and its neighbours places the period between samples.
  double a = nccf[chosen - 1], b = nccf[chosen], c = nccf[chosen + 1];
  double curvature = a - 2 * b + c;
  double shift = curvature < 0 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
  double f0 = kSpeechRate / (chosen + shift);
  // The 40 ms window can hold the tail of a phrase whose centre has already gone quiet; the
  // voicing describes the frame's instant, so it fades with the energy around the centre.
  double presence = centre_power / (centre_power + kNoiseFloor);
  return {static_cast<float>(std::log2(f0 / kReferenceHz)),
          static_cast<float>(std::clamp(b, 0.0, 1.0) * presence)};
}

// The frames whose pitch is trusted: voiced, with another voiced frame within 20 ms. A lone
// voiced frame is most often a consonant burst that happens to correlate.
std::vector<bool> pitch_anchors(const std::vector<PitchFrame>& frames) {
  const size_t n = frames.size();
  std::vector<bool> voiced(n), anchors(n);
  for (size_t i = 0; i < n; ++i) voiced[i] = frames[i].voicing >= kPitchVoicedThreshold;
  for (size_t i = 0; i < n; ++i) {
    size_t count = 0;
    for (size_t k = i < kReach ? 0 : i - kReach; k < std::min(n, i + kReach + 1); ++k)
      count += voiced[k];
    anchors[i] = voiced[i] && count >= 2;
  }
  return anchors;
}

// Octave slips happen in single frames at voice onsets and offsets, where the window holds
// two different sounds; the median of the anchors within 20 ms removes them.
void remove_octave_slips(std::vector<PitchFrame>& frames, const std::vector<bool>& anchors) {
  const size_t n = frames.size();
  std::vector<float> raw(n);
  for (size_t i = 0; i < n; ++i) raw[i] = frames[i].log_pitch;
  std::vector<float> near;
  for (size_t i = 0; i < n; ++i) {
    if (!anchors[i]) continue;
    near.clear();
    for (size_t k = i < kReach ? 0 : i - kReach; k < std::min(n, i + kReach + 1); ++k)
      if (anchors[k]) near.push_back(raw[k]);
    // With an even count the lower middle wins: the slips seen in practice are upwards.
    auto middle = near.begin() + static_cast<std::ptrdiff_t>((near.size() - 1) / 2);
    std::nth_element(near.begin(), middle, near.end());
    frames[i].log_pitch = *middle;
  }
}

// Every frame that is not an anchor takes the pitch interpolated between the anchors around it.
void bridge(std::vector<PitchFrame>& frames, const std::vector<bool>& anchors) {
  const size_t n = frames.size();
  size_t previous = n;  // last anchor seen, n while there is none
  for (size_t i = 0; i <= n; ++i) {
    if (i < n && !anchors[i]) continue;
    size_t gap_begin = previous == n ? 0 : previous + 1;
    float from = previous == n ? (i < n ? frames[i].log_pitch : 0.0f) : frames[previous].log_pitch;
    float to = i < n ? frames[i].log_pitch : from;
    for (size_t k = gap_begin; k < i; ++k) {
      float w = static_cast<float>(k + 1 - gap_begin) / static_cast<float>(i + 1 - gap_begin);
      frames[k].log_pitch = from + w * (to - from);
    }
    previous = i;
  }
}

}  // namespace

std::vector<PitchFrame> track_pitch(std::span<const float> speech, size_t frames, int hop) {
  std::vector<PitchFrame> out(frames);
  cv::Mat windows, spectrum, power, acf;
  std::vector<double> centre_power(kPitchBlockFrames);
  for (size_t first = 0; first < frames; first += kPitchBlockFrames) {
    const int rows = static_cast<int>(std::min<size_t>(kPitchBlockFrames, frames - first));
    windows = cv::Mat::zeros(rows, kPitchFftSize, CV_32F);
    for (int r = 0; r < rows; ++r) {
      float* row = windows.ptr<float>(r);
      int64_t centre = static_cast<int64_t>(first + r) * hop;
      copy_window(speech, centre - kPitchWindow / 2, std::span<float>(row, kPitchWindow));
      double power = 0;
      for (int i = (kPitchWindow - kCentreWindow) / 2; i < (kPitchWindow + kCentreWindow) / 2; ++i)
        power += double{row[i]} * row[i];
      centre_power[r] = power / kCentreWindow;
      double mean = 0;
      for (int i = 0; i < kPitchWindow; ++i) mean += row[i];
      mean /= kPitchWindow;
      for (int i = 0; i < kPitchWindow; ++i) row[i] -= static_cast<float>(mean);
    }
    cv::dft(windows, spectrum, cv::DFT_ROWS);
    cv::mulSpectrums(spectrum, spectrum, power, cv::DFT_ROWS, true);
    cv::dft(power, acf, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_ROWS | cv::DFT_REAL_OUTPUT);
    for (int r = 0; r < rows; ++r)
      out[first + r] = estimate(windows.ptr<float>(r), acf.ptr<float>(r), centre_power[r]);
  }
  std::vector<bool> anchors = pitch_anchors(out);
  remove_octave_slips(out, anchors);
  bridge(out, anchors);
  return out;
}

}  // namespace vkg::audio
