#include "synthetic/keyframes.h"

#include <algorithm>

namespace vkg::synthetic {
namespace {

// The Fritsch-Carlson slope of one channel at key k: zero at the ends and where the
// channel turns back or holds, else the weighted harmonic mean of the neighbouring secants.
double slope(const std::vector<Keyframe>& keys, size_t k, int c) {
  if (k == 0 || k + 1 >= keys.size()) return 0;
  const double h0 = keys[k].time - keys[k - 1].time, h1 = keys[k + 1].time - keys[k].time;
  const double d0 = (keys[k].value[c] - keys[k - 1].value[c]) / h0;
  const double d1 = (keys[k + 1].value[c] - keys[k].value[c]) / h1;
  if (d0 * d1 <= 0) return 0;
  const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
  return (w0 + w1) / (w0 / d0 + w1 / d1);
}

}  // namespace

Channels sample(const std::vector<Keyframe>& keys, double t) {
  if (keys.empty()) return {};
  if (t <= keys.front().time) return keys.front().value;
  if (t >= keys.back().time) return keys.back().value;
  const auto next = std::upper_bound(keys.begin(), keys.end(), t,
                                     [](double x, const Keyframe& k) { return x < k.time; });
  const auto k = size_t(next - keys.begin()) - 1;
  const Keyframe& a = keys[k];
  const Keyframe& b = keys[k + 1];
  const double h = b.time - a.time;
  const double u = (t - a.time) / h;
  // Cubic Hermite basis.
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  Channels out;
  for (int c = 0; c < kChannels; ++c)
    out[c] = h00 * a.value[c] + h10 * h * slope(keys, k, c) + h01 * b.value[c] +
             h11 * h * slope(keys, k + 1, c);
  return out;
}

}  // namespace vkg::synthetic
