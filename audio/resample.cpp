#include "audio/resample.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace vkg::audio {
namespace {

constexpr double kRolloff = 0.95;
constexpr double kZeroCrossings = 64;
constexpr double kKaiserBeta = 9.0;
// Up to this many coefficients the kernel is tabulated exactly, one row per phase. Rates
// that share no small factor (44101 -> 16000 has 16000 phases) use a grid of phases instead,
// interpolated linearly between neighbours: the cost per output sample is then the same
// whatever the two rates are, and the kernel's smoothness keeps the interpolation error far
// below the stop-band level (tests/audio/resample_test.cpp).
constexpr int64_t kMaxTableSize = int64_t{1} << 22;
constexpr int64_t kGridPhases = 1024;

double bessel_i0(double x) {
  double term = 1, sum = 1;
  for (int k = 1; term > 1e-12 * sum; ++k) {
    term *= (x / (2 * k)) * (x / (2 * k));
    sum += term;
  }
  return sum;
}

class Kernel {
 public:
  Kernel(int from_rate, int to_rate) {
    int g = std::gcd(from_rate, to_rate);
    up_ = to_rate / g;
    down_ = from_rate / g;
    cutoff_ = kRolloff * std::min(1.0, static_cast<double>(to_rate) / from_rate);
    half_width_ = kZeroCrossings / cutoff_;
    reach_ = static_cast<int64_t>(std::ceil(half_width_));
    exact_ = up_ * taps() <= kMaxTableSize;
    // The grid holds both ends (fractions 0 and 1) so that interpolation never wraps.
    rows_ = exact_ ? up_ : std::clamp<int64_t>(kMaxTableSize / taps() - 1, 64, kGridPhases) + 1;
    table_.resize(static_cast<size_t>(rows_ * taps()));
    for (int64_t row = 0; row < rows_; ++row) {
      double frac = exact_ ? static_cast<double>(row) / static_cast<double>(up_)
                           : static_cast<double>(row) / static_cast<double>(rows_ - 1);
      fill(frac, &table_[row * taps()]);
    }
  }

  int64_t up() const { return up_; }
  int64_t down() const { return down_; }
  int64_t reach() const { return reach_; }
  int64_t taps() const { return 2 * reach_; }

  // Coefficients for inputs n0 - reach + 1 ... n0 + reach, where the output lies at input
  // position n0 + phase / up. `scratch` holds interpolated rows (taps() floats).
  const float* phase(int64_t phase, std::vector<float>& scratch) const {
    if (exact_) return &table_[phase * taps()];
    double at =
        static_cast<double>(phase) / static_cast<double>(up_) * static_cast<double>(rows_ - 1);
    int64_t row = std::min<int64_t>(static_cast<int64_t>(at), rows_ - 2);
    float w = static_cast<float>(at - static_cast<double>(row));
    const float* a = &table_[row * taps()];
    const float* b = a + taps();
    for (int64_t k = 0; k < taps(); ++k) scratch[k] = a[k] + w * (b[k] - a[k]);
    return scratch.data();
  }

 private:
  double value(double offset) const {
    double u = offset / half_width_;
    if (std::fabs(u) >= 1) return 0;
    double x = std::numbers::pi * cutoff_ * offset;
    double sinc = x == 0 ? 1 : std::sin(x) / x;
    return cutoff_ * sinc * bessel_i0(kKaiserBeta * std::sqrt(1 - u * u)) / bessel_i0(kKaiserBeta);
  }

  // The kernel at input offsets k - reach + 1 - frac, scaled to unit sum so that a constant
  // passes unchanged, whatever the phase.
  void fill(double frac, float* out) const {
    double sum = 0;
    for (int64_t k = 0; k < taps(); ++k) {
      double h = value(static_cast<double>(k - reach_ + 1) - frac);
      out[k] = static_cast<float>(h);
      sum += h;
    }
    for (int64_t k = 0; k < taps(); ++k) out[k] = static_cast<float>(out[k] / sum);
  }

  int64_t up_ = 1;
  int64_t down_ = 1;
  double cutoff_ = 1;  // as a fraction of the input Nyquist frequency
  double half_width_ = 0;
  int64_t reach_ = 0;
  bool exact_ = true;
  int64_t rows_ = 0;
  std::vector<float> table_;
};

}  // namespace

std::vector<float> resample(std::span<const float> input, int from_rate, int to_rate) {
  if (from_rate <= 0 || to_rate <= 0)
    throw std::invalid_argument("resample: rates must be positive, got " +
                                std::to_string(from_rate) + " and " + std::to_string(to_rate));
  if (from_rate == to_rate) return {input.begin(), input.end()};
  Kernel kernel(from_rate, to_rate);
  const auto n = static_cast<int64_t>(input.size());
  const int64_t out_count = (n * kernel.up() + kernel.down() - 1) / kernel.down();
  std::vector<float> output(static_cast<size_t>(out_count));
  std::vector<float> scratch(static_cast<size_t>(kernel.taps()));
  for (int64_t m = 0; m < out_count; ++m) {
    int64_t position = m * kernel.down();
    int64_t n0 = position / kernel.up();
    const float* h = kernel.phase(position % kernel.up(), scratch);
    int64_t first = n0 - kernel.reach() + 1;
    int64_t k_begin = std::max<int64_t>(0, -first);
    int64_t k_end = std::min<int64_t>(kernel.taps(), n - first);
    double acc = 0;
    for (int64_t k = k_begin; k < k_end; ++k) acc += double{h[k]} * input[first + k];
    output[m] = static_cast<float>(acc);
  }
  return output;
}

}  // namespace vkg::audio
