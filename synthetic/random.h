#pragma once
// The synthetic speaker's random numbers: SplitMix64 and distributions written out here, so
// that a seed gives the same speaker with any standard library (std:: distributions are
// implementation-defined).
#include <cmath>
#include <cstdint>
#include <numbers>

namespace vkg::synthetic {

class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  // A generator for a named part of the seed's speaker (a clip, a gesture), independent of
  // how many numbers other parts drew.
  Random fork(uint64_t salt) const { return Random(mix(state_ ^ mix(salt + 0x9e3779b97f4a7c15))); }

  uint64_t next() {
    state_ += 0x9e3779b97f4a7c15;
    return mix(state_);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) { return lo + int(next() % uint64_t(hi - lo + 1)); }  // [lo, hi]
  bool chance(double p) { return uniform() < p; }
  double normal() {
    const double u = 1 - uniform(), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
  }

 private:
  static uint64_t mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9;
    z = (z ^ (z >> 27)) * 0x94d049bb133111eb;
    return z ^ (z >> 31);
  }
  uint64_t state_;
};

}  // namespace vkg::synthetic
