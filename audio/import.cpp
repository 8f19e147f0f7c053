#include "audio/import.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "audio/clock.h"
#include "io/error.h"
#include "io/npy.h"

namespace vkg::audio {

FeatureTrack read_feature_file(const std::filesystem::path& path, double rate) {
  const std::string where = path.string();
  if (!(std::isfinite(rate) && rate > 0))
    throw InputError(where + ": the feature rate must be positive, got " + std::to_string(rate));
  io::Array array = io::read_npy(path);
  if (array.dtype != "<f4" && array.dtype != "<f8")
    throw InputError(where + ": expected float32 or float64 features, got dtype '" + array.dtype +
                     "'");
  io::require_shape(array, {io::kAny, kFeatureDims}, where);
  if (array.shape[0] == 0) throw InputError(where + ": the feature array has no frames");
  FeatureTrack track;
  track.rate = rate;
  track.values = io::to_float(array, where);
  // Checked after the conversion, so float64 values too large for float32 are caught as well.
  io::require_finite(track.values, where);
  return track;
}

FeatureTrack to_video_rate(FeatureTrack track, const FeatureOptions& options) {
  Clock clock(options.fps, track.rate, static_cast<int64_t>(track.frames()));
  if (options.normalize) normalize(track);
  return resample_track(track, clock);
}

FeatureTrack import_features(const std::filesystem::path& path, double rate,
                             const FeatureOptions& options) {
  return to_video_rate(read_feature_file(path, rate), options);
}

}  // namespace vkg::audio
