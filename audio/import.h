#pragma once
// Features computed elsewhere (DeepSpeech's 29 character logits, typically at 50 fps), read
// from .npy and put through the same normalisation and resampling as the built-in ones.
#include <filesystem>

#include "audio/feature_track.h"
#include "audio/features.h"

namespace vkg::audio {

// A float32 or float64 [T, 29] array with T >= 1 and finite values, frame i at i / rate.
// Throws naming the file otherwise.
FeatureTrack read_feature_file(const std::filesystem::path& path, double rate);

// Normalised if asked, then resampled to options.fps. The clip is taken to last
// frames / rate seconds, so it gets round(frames / rate * fps) frames.
FeatureTrack to_video_rate(FeatureTrack track, const FeatureOptions& options);

// read_feature_file() then to_video_rate().
FeatureTrack import_features(const std::filesystem::path& path, double rate,
                             const FeatureOptions& options);

}  // namespace vkg::audio
