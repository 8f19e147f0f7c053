#pragma once
// The built-in speech features: 29 values every 10 ms from 16 kHz mono audio, in place of
// the 29 DeepSpeech character logits the seed paper used (which this system cannot run).
//
//   [0, 26)  MFCC c1..c26: 40 triangular mel bands (HTK mel scale, 20-7600 Hz) over the
//            power spectrum of a 25 ms Hamming window of the pre-emphasised (0.97) signal,
//            ln with a floor of 1e-9 (about 16-bit noise in a band), orthonormal DCT-II.
//            c0 is left out: the level is [26].
//   26       log energy: ln of the mean square of the 25 ms window, floored at 1e-10
//            (-100 dBFS, about the noise of 16-bit audio).
//   27       log pitch: log2(F0 / 150 Hz) from a 40 ms window, 60-400 Hz, bridged across
//            unvoiced frames (see pitch.h).
//   28       voicing: the normalised cross-correlation peak of that window, in [0, 1].
//
// Why this set: the character logits are a learned read-out of the short-time spectral
// envelope, which 26 cepstra carry at the same width; energy and pitch carry the emphasis
// and rhythm that beat gestures follow and that logits only hint at. There are 40 bands for
// 26 cepstra so that the cepstra smooth the log-mel spectrum rather than re-encode all of
// it. 7600 Hz stays below the resampler's roll-off, so the features do not depend on the
// rate the speech was recorded at. Values are in their natural units (not normalised
// unless asked for): cepstra of a few units, energy from -23 (silence) to about 0.
//
// Frame j is centred on sample 160 j, i.e. it describes the instant j / 100 s; windows
// reaching past the clip see silence.
#include <cstddef>
#include <span>

#include "audio/feature_track.h"

namespace vkg::audio {

inline constexpr int kSpeechRate = 16000;
inline constexpr int kHop = 160;                                     // 10 ms
inline constexpr double kAnalysisRate = double{kSpeechRate} / kHop;  // 100 frames per second
inline constexpr size_t kMfccCount = 26;
inline constexpr size_t kLogEnergy = 26;
inline constexpr size_t kLogPitch = 27;
inline constexpr size_t kVoicing = 28;

// One frame per 10 ms, for every instant from 0 to the end of the clip:
// speech.size() / 160 + 1 frames at kAnalysisRate. `speech` is 16 kHz mono.
FeatureTrack analyze_speech(std::span<const float> speech);

}  // namespace vkg::audio
