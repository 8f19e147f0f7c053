#include "body/savitzky_golay.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace vkg::body {

SavitzkyGolay::SavitzkyGolay(int window, int order) : window_(window) {
  if (window < 1 || window % 2 == 0 || order < 0 || order >= window)
    throw std::invalid_argument("Savitzky-Golay: the window must be odd and above the order");
  // Least squares over the window's positions x = i - half: coefficients = (V^T V)^-1 V^T y,
  // so the fitted value at position p is row(p) of V (V^T V)^-1 V^T.
  const int h = window / 2;
  Eigen::MatrixXd v(window, order + 1);
  for (int i = 0; i < window; ++i)
    for (int k = 0; k <= order; ++k) v(i, k) = std::pow(double(i - h), k);
  const Eigen::MatrixXd hat = v * (v.transpose() * v).ldlt().solve(v.transpose());
  weights_.resize(size_t(window) * window);
  for (int p = 0; p < window; ++p)
    for (int i = 0; i < window; ++i) weights_[size_t(p) * window + i] = hat(p, i);
}

void SavitzkyGolay::filter_frame(std::span<const float> in, uint32_t frames, uint32_t channels,
                                 uint32_t t, std::span<float> out_frame) const {
  const uint32_t w = uint32_t(window_), h = uint32_t(half());
  if (frames < w || in.size() != size_t(frames) * channels || out_frame.size() != channels ||
      t >= frames)
    throw std::invalid_argument("Savitzky-Golay: a frame outside a long enough array");
  // The window's first frame and the position of t in it.
  const uint32_t first = t < h ? 0 : t + h >= frames ? frames - w : t - h;
  const double* weights = weights_.data() + size_t(t - first) * w;
  for (uint32_t c = 0; c < channels; ++c) {
    double sum = 0;
    for (uint32_t i = 0; i < w; ++i) sum += weights[i] * in[size_t(first + i) * channels + c];
    out_frame[c] = float(sum);
  }
}

std::vector<float> SavitzkyGolay::operator()(std::span<const float> in, uint32_t frames,
                                             uint32_t channels) const {
  std::vector<float> out(in.begin(), in.end());
  if (frames < uint32_t(window_)) return out;
  for (uint32_t t = 0; t < frames; ++t)
    filter_frame(in, frames, channels, t,
                 std::span<float>(out).subspan(size_t(t) * channels, channels));
  return out;
}

}  // namespace vkg::body
