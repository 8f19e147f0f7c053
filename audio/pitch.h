#pragma once
// Pitch and voicing from the normalised cross-correlation function (NCCF) of a 40 ms window
// (long enough to hold 2.4 periods of a 60 Hz voice), searched over 60-400 Hz.
#include <span>
#include <vector>

namespace vkg::audio {

struct PitchFrame {
  // log2(F0 / 150 Hz): one unit per octave, 0 in the middle of the search range, median-
  // filtered over 50 ms of voiced frames. Frames that are not voiced (or voiced alone) take
  // the value interpolated between the nearest voiced frames (held at the ends, 0 when
  // nothing is voiced), so the track never jumps to an arbitrary code value.
  float log_pitch = 0;
  // The NCCF peak, in [0, 1]: near 1 for a periodic voice, near 0 for noise and silence.
  float voicing = 0;
};

// One estimate per frame centred on sample j * hop of a 16 kHz signal, for j < frames.
std::vector<PitchFrame> track_pitch(std::span<const float> speech, size_t frames, int hop);

}  // namespace vkg::audio
