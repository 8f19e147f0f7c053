#pragma once
// Central finite differences of a scalar loss, for checking backward kernels and
// analytic gradients against their CPU forward reference (computed in double).
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <span>
#include <vector>

namespace vkg::testing_support {

struct GradientCheck {
  double max_abs_error = 0;
  double max_rel_error = 0;  // |analytic - numeric| / max(|numeric|, 1e-3)
  size_t checked = 0;
};

// Compares analytic[i] with (L(x + h e_i) - L(x - h e_i)) / 2h at up to `samples` indices
// (all when x is small), chosen deterministically.
inline GradientCheck check_gradient(const std::function<double(std::span<const double>)>& loss,
                                    std::vector<double> x, std::span<const double> analytic,
                                    double h = 1e-4, size_t samples = 48, uint32_t seed = 7) {
  std::vector<size_t> indices(x.size());
  std::iota(indices.begin(), indices.end(), 0);
  if (indices.size() > samples) {
    std::mt19937 rng(seed);
    std::shuffle(indices.begin(), indices.end(), rng);
    indices.resize(samples);
  }
  GradientCheck result;
  for (size_t i : indices) {
    double saved = x[i];
    x[i] = saved + h;
    double up = loss(x);
    x[i] = saved - h;
    double down = loss(x);
    x[i] = saved;
    double numeric = (up - down) / (2 * h);
    double err = std::abs(analytic[i] - numeric);
    result.max_abs_error = std::max(result.max_abs_error, err);
    result.max_rel_error = std::max(result.max_rel_error, err / std::max(std::abs(numeric), 1e-3));
    ++result.checked;
  }
  return result;
}

// A random linear loss L(y) = sum_i w_i y_i: its gradient dL/dy = w is what a backward
// kernel receives as dy.
inline std::vector<double> loss_weights(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  std::vector<double> w(n);
  for (double& v : w) v = dist(rng);
  return w;
}

inline double weighted_sum(std::span<const double> y, std::span<const double> w) {
  double s = 0;
  for (size_t i = 0; i < y.size(); ++i) s += y[i] * w[i];
  return s;
}

}  // namespace vkg::testing_support
