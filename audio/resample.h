#pragma once
// Band-limited sample-rate conversion by a Kaiser-windowed sinc, evaluated exactly for the
// rational ratio between the two rates (polyphase). Linear interpolation would alias the
// 4-8 kHz band of a 44.1 kHz recording down into the speech band, so it is not used here.
//
// The low-pass keeps 95% of the lower Nyquist frequency (7.6 kHz when going to 16 kHz),
// spans 64 zero crossings each side and has about 90 dB stop-band attenuation; at 16 kHz
// the pass band is flat to within 1e-4 up to about 7.2 kHz.
#include <span>
#include <vector>

namespace vkg::audio {

// Output sample m lies at time m / to_rate, the same instant as input position
// m * from_rate / to_rate, so a resampled clip stays aligned with the original.
// The output has ceil(n * to_rate / from_rate) samples: it covers the whole input.
std::vector<float> resample(std::span<const float> input, int from_rate, int to_rate);

}  // namespace vkg::audio
