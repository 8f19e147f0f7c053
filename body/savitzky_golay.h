#pragma once
// The Savitzky-Golay filter the DR² authors' inference applies to the generated parameters
// after the recurrent windows (docs/references.md), and fitting to the captured motion
// (fitting/smooth_motion.h): each value becomes the value at its frame of
// the least-squares polynomial of degree `order` through the `window` frames centred on it.
// Near the ends, where the window would run out, the polynomial through the first (last)
// `window` frames is evaluated at the frame instead (scipy.signal.savgol_filter's "interp"
// mode). A polynomial of degree <= order passes through unchanged.
#include <cstdint>
#include <span>
#include <vector>

namespace vkg::body {

class SavitzkyGolay {
 public:
  // `window` odd, order < window.
  SavitzkyGolay(int window = 11, int order = 5);
  int window() const { return window_; }
  int half() const { return window_ / 2; }

  // Frame t of a [frames, channels] array, filtered (frames >= window).
  void filter_frame(std::span<const float> in, uint32_t frames, uint32_t channels, uint32_t t,
                    std::span<float> out_frame) const;
  // The whole array; shorter than a window it is copied unchanged.
  std::vector<float> operator()(std::span<const float> in, uint32_t frames,
                                uint32_t channels) const;

 private:
  int window_;
  // weights_[p * window + i]: the weight of the window's frame i for the value at position p
  // (p = half: the centre; p < half: the first frames of a clip; p > half: the last).
  std::vector<double> weights_;
};

}  // namespace vkg::body
