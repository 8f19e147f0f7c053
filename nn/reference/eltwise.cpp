#include "nn/reference/eltwise.h"

namespace vkg::nn::reference {

std::vector<double> leaky_relu(std::span<const float> x, double slope) {
  std::vector<double> y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = x[i] > 0 ? double(x[i]) : slope * x[i];
  return y;
}

std::vector<double> leaky_relu_backward(std::span<const float> x, std::span<const float> dy,
                                        double slope, std::span<const float> prior) {
  std::vector<double> dx(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    dx[i] = x[i] > 0 ? double(dy[i]) : slope * dy[i];
    if (!prior.empty()) dx[i] += prior[i];
  }
  return dx;
}

}  // namespace vkg::nn::reference
