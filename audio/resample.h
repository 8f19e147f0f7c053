#pragma once
// Band-limited sample-rate conversion by a Kaiser-windowed sinc, polyphase: tabulated
// exactly for each phase of the rational ratio between the two rates when that table is
// small, else on a grid of 1024 phases interpolated linearly, so that the cost per output
// sample does not depend on how the rates factor (44101 Hz costs what 44100 Hz does). Linear
// interpolation would fold the 8-22 kHz content of a 44.1 kHz recording back into the speech band,
// so it is not used.
//
// The low-pass cuts at 95% of the lower Nyquist frequency (7.6 kHz when going to 16 kHz) and
// spans 64 zero crossings each side. Measured (tests/audio/resample_test.cpp): tones up to
// 7 kHz come through within 1e-5 of full scale, and everything above the new Nyquist is
// attenuated by more than 100 dB.
#include <span>
#include <vector>

namespace vkg::audio {

// Output sample m lies at time m / to_rate, the same instant as input position
// m * from_rate / to_rate, so a resampled clip stays aligned with the original.
// The output has ceil(n * to_rate / from_rate) samples: it covers the whole input.
std::vector<float> resample(std::span<const float> input, int from_rate, int to_rate);

}  // namespace vkg::audio
