#include "nn/reference/interp.h"

#include <algorithm>
#include <cmath>

namespace vkg::nn::reference {
namespace {

struct Source {
  uint32_t i0, i1;
  double lambda;
};

// PyTorch's align_corners=False rule, with the scale n_in / n_out of a given output size.
Source source(uint32_t t, uint32_t n_in, uint32_t n_out) {
  double s = std::max((t + 0.5) * double(n_in) / double(n_out) - 0.5, 0.0);
  auto i0 = static_cast<uint32_t>(s);
  return {i0, std::min(i0 + 1, n_in - 1), s - i0};
}

}  // namespace

std::vector<double> interpolate_linear(std::span<const double> x, uint32_t rows, uint32_t n_in,
                                       uint32_t n_out) {
  std::vector<double> y(size_t(rows) * n_out);
  for (uint32_t r = 0; r < rows; ++r)
    for (uint32_t t = 0; t < n_out; ++t) {
      Source s = source(t, n_in, n_out);
      const double* row = &x[size_t(r) * n_in];
      y[size_t(r) * n_out + t] = (1 - s.lambda) * row[s.i0] + s.lambda * row[s.i1];
    }
  return y;
}

std::vector<double> interpolate_linear_backward(std::span<const double> dy, uint32_t rows,
                                                uint32_t n_in, uint32_t n_out) {
  std::vector<double> dx(size_t(rows) * n_in, 0.0);
  for (uint32_t r = 0; r < rows; ++r)
    for (uint32_t t = 0; t < n_out; ++t) {
      Source s = source(t, n_in, n_out);
      double g = dy[size_t(r) * n_out + t];
      dx[size_t(r) * n_in + s.i0] += (1 - s.lambda) * g;
      dx[size_t(r) * n_in + s.i1] += s.lambda * g;
    }
  return dx;
}

}  // namespace vkg::nn::reference
