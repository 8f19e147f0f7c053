#include "nn/reference/velocity.h"

namespace vkg::nn::reference {

std::vector<double> velocity(std::span<const double> x, uint32_t time) {
  std::vector<double> v(x.size(), 0.0);
  for (size_t r = 0; r < x.size() / time; ++r)
    for (uint32_t t = 1; t < time; ++t) v[r * time + t] = x[r * time + t] - x[r * time + t - 1];
  return v;
}

std::vector<double> velocity_backward(std::span<const double> dv, uint32_t time) {
  // v[t] = x[t] - x[t - 1] sends dv[t] to x[t] with +1 and to x[t - 1] with -1.
  std::vector<double> dx(dv.size(), 0.0);
  for (size_t r = 0; r < dv.size() / time; ++r)
    for (uint32_t t = 1; t < time; ++t) {
      dx[r * time + t] += dv[r * time + t];
      dx[r * time + t - 1] -= dv[r * time + t];
    }
  return dx;
}

}  // namespace vkg::nn::reference
