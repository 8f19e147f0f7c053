#include "nn/reference/concat.h"

#include <numeric>

namespace vkg::nn::reference {

std::vector<double> concat_channels(const std::vector<std::span<const double>>& parts,
                                    std::span<const uint32_t> channels, uint32_t batch,
                                    uint32_t inner) {
  std::vector<double> y;
  for (uint32_t n = 0; n < batch; ++n)
    for (size_t i = 0; i < parts.size(); ++i) {
      size_t row = size_t(channels[i]) * inner;
      y.insert(y.end(), parts[i].begin() + n * row, parts[i].begin() + (n + 1) * row);
    }
  return y;
}

std::vector<std::vector<double>> split_channels(std::span<const double> whole,
                                                std::span<const uint32_t> channels, uint32_t batch,
                                                uint32_t inner) {
  std::vector<std::vector<double>> parts(channels.size());
  auto at = whole.begin();
  for (uint32_t n = 0; n < batch; ++n)
    for (size_t i = 0; i < channels.size(); ++i) {
      size_t row = size_t(channels[i]) * inner;
      parts[i].insert(parts[i].end(), at, at + row);
      at += row;
    }
  return parts;
}

std::vector<double> repeat_time(std::span<const double> x, uint32_t time) {
  std::vector<double> y;
  y.reserve(x.size() * time);
  for (double v : x) y.insert(y.end(), time, v);
  return y;
}

std::vector<double> repeat_time_backward(std::span<const double> dy, uint32_t time) {
  std::vector<double> dx(dy.size() / time);
  for (size_t r = 0; r < dx.size(); ++r)
    dx[r] = std::accumulate(dy.begin() + r * time, dy.begin() + (r + 1) * time, 0.0);
  return dx;
}

}  // namespace vkg::nn::reference
