#pragma once
// Cutting analysis windows out of a signal. Frames are centred on their instant, so windows
// near either end of the clip reach past it; the missing samples count as silence.
#include <algorithm>
#include <cstdint>
#include <span>

namespace vkg::audio {

// Copies signal[begin, begin + out.size()) into out, with zeros outside the signal.
inline void copy_window(std::span<const float> signal, int64_t begin, std::span<float> out) {
  const auto n = static_cast<int64_t>(signal.size());
  for (size_t i = 0; i < out.size(); ++i) {
    int64_t at = begin + static_cast<int64_t>(i);
    out[i] = at >= 0 && at < n ? signal[static_cast<size_t>(at)] : 0.0f;
  }
}

}  // namespace vkg::audio
