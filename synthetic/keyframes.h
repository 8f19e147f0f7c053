#pragma once
// A gesture channel set given by keyframes and joined by monotone cubic (PCHIP, Fritsch-
// Carlson) interpolation: each channel passes through its keys without overshoot, stops
// (zero slope) only where it turns back or holds, and moves on smoothly through keys it
// passes. A beat stroke thus stops the hand at its apex, while the top of the preparation,
// where only the height turns back, is passed without a stop.
#include <array>
#include <vector>

namespace vkg::synthetic {

inline constexpr int kChannels = 4;  // lift, forward, lateral, wrist flick
using Channels = std::array<double, kChannels>;

struct Keyframe {
  double time;  // seconds, increasing along a track
  Channels value;
};

// The value at time t; constant before the first key and after the last; zeros when empty.
Channels sample(const std::vector<Keyframe>& keys, double t);

}  // namespace vkg::synthetic
