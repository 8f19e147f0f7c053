#include "audio/feature_track.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vkg::audio {
namespace {

// In the features' own units (nepers of energy, octaves of pitch, DeepSpeech logits): a
// dimension that varies less than this over an utterance carries nothing but rounding.
constexpr double kMinStd = 1e-3;

}  // namespace

void normalize(FeatureTrack& track) {
  const size_t frames = track.frames();
  if (frames == 0) return;
  for (size_t d = 0; d < kFeatureDims; ++d) {
    double sum = 0, sum_sq = 0;
    for (size_t i = 0; i < frames; ++i) sum += track.values[i * kFeatureDims + d];
    const double mean = sum / static_cast<double>(frames);
    for (size_t i = 0; i < frames; ++i) {
      double centred = track.values[i * kFeatureDims + d] - mean;
      sum_sq += centred * centred;
    }
    const double std_dev = std::sqrt(sum_sq / static_cast<double>(frames));
    const double scale = std_dev > kMinStd ? 1 / std_dev : 1;
    for (size_t i = 0; i < frames; ++i) {
      float& v = track.values[i * kFeatureDims + d];
      v = static_cast<float>((v - mean) * scale);
    }
  }
}

FeatureTrack resample_track(const FeatureTrack& track, const Clock& clock) {
  const size_t source_frames = track.frames();
  if (source_frames == 0) throw std::invalid_argument("resample_track: empty feature track");
  FeatureTrack out;
  out.rate = clock.fps();
  const auto count = static_cast<size_t>(clock.frames());
  out.values.resize(count * kFeatureDims);
  const double last = static_cast<double>(source_frames - 1);
  for (size_t t = 0; t < count; ++t) {
    double position = std::clamp(clock.time(static_cast<int64_t>(t)) * track.rate, 0.0, last);
    auto i0 = static_cast<size_t>(position);
    size_t i1 = std::min(i0 + 1, source_frames - 1);
    double w = position - static_cast<double>(i0);
    for (size_t d = 0; d < kFeatureDims; ++d) {
      double a = track.values[i0 * kFeatureDims + d];
      double b = track.values[i1 * kFeatureDims + d];
      out.values[t * kFeatureDims + d] = static_cast<float>(a + w * (b - a));
    }
  }
  return out;
}

}  // namespace vkg::audio
