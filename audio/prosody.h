#pragma once
// The rhythm and melody of speech, read from the built-in analysis (analysis.h): a smoothed
// loudness envelope, syllable onsets and the stressed ones among them, pitch accents and
// pauses. The synthetic speaker (speaker/) makes its gestures from these, and the motion
// metrics judge generated gestures against them, so both share these definitions.
//
// Definitions (all at the analysis rate of 100 frames per second unless said otherwise):
//   loudness   the log energy (analysis.h [26]) in dB relative to the clip's 95th percentile,
//              mapped linearly from -40 dB -> 0 to 0 dB -> 1 and clamped to [0, 1], then
//              smoothed by a centred Gaussian of sigma 20 ms (about the time the jaw needs).
//              Relative to the clip, so a quiet recording of the same speech gives the same
//              envelope; the reference is never below -60 dBFS, so silence stays at 0.
//   onset      a syllable onset: a local maximum of the envelope's rise r(j) = L(j+2) - L(j-2)
//              with r >= 0.1 (a rise of a tenth of the range within 40 ms), at least 100 ms
//              after the previous onset (the larger rise wins), followed within 150 ms by a
//              nucleus: an envelope peak of at least 0.4. The onset's time is the frame of the
//              steepest rise; its strength is the nucleus peak.
//   stressed   an onset whose prominence (nucleus peak + 0.5 x the pitch rise over the clip's
//              voiced median, in octaves, when the nucleus is voiced) is at least the median
//              prominence of the clip's onsets and whose nucleus is at least 0.6, with at least
//              250 ms between stressed onsets (the more prominent wins). These are the beats.
//   accent     a pitch accent: a local maximum of the log pitch over voiced frames (voicing
//              >= 0.5, loudness >= 0.3) at least 0.08 octave (about one semitone) above the
//              clip's voiced median and the highest voiced pitch within +-200 ms, at least
//              300 ms after the previous accent.
//   pause      a run of frames with loudness below 0.2 lasting at least 150 ms; the silence
//              before the first and after the last speech count too.
#include <span>
#include <vector>

#include "audio/clock.h"
#include "audio/feature_track.h"

namespace vkg::audio {

struct ProsodyEvent {
  double time = 0;      // seconds from the start of the clip
  double strength = 0;  // onsets: the nucleus loudness; accents: octaves above the median
};

struct Pause {
  double begin = 0;  // seconds
  double end = 0;
  double duration() const { return end - begin; }
};

struct Prosody {
  double rate = 0;                     // of loudness, pitch and voicing (the analysis rate)
  std::vector<float> loudness;         // the smoothed envelope in [0, 1]
  std::vector<float> log_pitch;        // analysis.h [27]: log2(F0 / 150 Hz), bridged when unvoiced
  std::vector<float> voicing;          // analysis.h [28]
  std::vector<ProsodyEvent> onsets;    // every syllable onset, in time order
  std::vector<ProsodyEvent> stressed;  // the stressed subset of onsets (the beats)
  std::vector<ProsodyEvent> accents;   // pitch accents
  std::vector<Pause> pauses;           // in time order, not overlapping
  double duration = 0;                 // of the clip, seconds

  // Whether instant t (seconds) lies in a pause of at least `min_duration` seconds.
  bool in_pause(double t, double min_duration) const;
};

// `track` is analyze_speech() output (kAnalysisRate, 29 values per frame); `duration` the
// clip's length in seconds. Throws std::invalid_argument on an empty track or another rate.
Prosody analyze_prosody(const FeatureTrack& track, double duration);

// analyze_speech() of 16 kHz mono speech, then analyze_prosody().
Prosody analyze_prosody(std::span<const float> speech);

// A series at `rate` (frame i at i / rate seconds) sampled at the clock's frame instants by
// linear interpolation, held beyond the ends: clock.frames() values. `series` must not be
// empty.
std::vector<float> on_clock(std::span<const float> series, double rate, const Clock& clock);

// The times of `events` in seconds (for beat metrics).
std::vector<double> event_times(std::span<const ProsodyEvent> events);

}  // namespace vkg::audio
