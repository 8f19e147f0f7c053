#include "audio/features.h"

#include <stdexcept>

#include "audio/analysis.h"
#include "audio/clock.h"
#include "audio/resample.h"
#include "io/error.h"

namespace vkg::audio {

FeatureTrack speech_features(const Audio& audio, const FeatureOptions& options,
                             const std::string& where) {
  Clock clock(options.fps, audio.sample_rate, static_cast<int64_t>(audio.samples.size()));
  if (options.normalize && is_silent(audio))
    throw InputError(where +
                     ": the audio is silent (peak below -80 dBFS); per-utterance "
                     "normalisation needs speech");
  FeatureTrack track = analyze_speech(resample(audio.samples, audio.sample_rate, kSpeechRate));
  if (options.normalize) normalize(track);
  return resample_track(track, clock);
}

FeatureTrack speech_features(const std::filesystem::path& path, const FeatureOptions& options) {
  return speech_features(decode(path), options, path.string());
}

}  // namespace vkg::audio
