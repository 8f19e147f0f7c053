#pragma once
// Speech in, network input out: the built-in features (analysis.h) of decoded audio,
// optionally normalised, on the video clock.
#include <filesystem>
#include <string>

#include "audio/decode.h"
#include "audio/feature_track.h"

namespace vkg::audio {

struct FeatureOptions {
  double fps = 30;
  // Per-utterance mean/variance normalisation, applied at the analysis rate before the
  // resampling to fps.
  bool normalize = false;
};

// Clock(fps, audio.sample_rate, audio.samples.size()).frames() frames at options.fps.
// `where` names the source in errors (normalising silence is one).
FeatureTrack speech_features(const Audio& audio, const FeatureOptions& options,
                             const std::string& where);

// decode() then speech_features().
FeatureTrack speech_features(const std::filesystem::path& path, const FeatureOptions& options);

}  // namespace vkg::audio
