#pragma once
// A sequence of 29-value feature frames at a fixed rate, and the two things every source of
// features goes through: per-utterance normalisation and linear resampling onto the video
// clock.
#include <cstddef>
#include <span>
#include <vector>

#include "audio/clock.h"

namespace vkg::audio {

inline constexpr size_t kFeatureDims = 29;

struct FeatureTrack {
  double rate = 0;            // frames per second; frame i describes the instant i / rate
  std::vector<float> values;  // [frames, kFeatureDims], row-major

  size_t frames() const { return values.size() / kFeatureDims; }
  std::span<const float> row(size_t i) const {
    return std::span<const float>(values).subspan(i * kFeatureDims, kFeatureDims);
  }
};

// Zero mean and unit variance per dimension over the whole track. A dimension that does not
// vary (pitch over unvoiced audio, say) is only centred, since scaling it would amplify noise.
void normalize(FeatureTrack& track);

// The track sampled at the clock's frame instants, interpolating linearly between the two
// nearest source frames and holding the first/last frame beyond the ends. Gives
// clock.frames() frames at clock.fps(). The track must not be empty.
FeatureTrack resample_track(const FeatureTrack& track, const Clock& clock);

}  // namespace vkg::audio
