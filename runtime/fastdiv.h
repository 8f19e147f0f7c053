#pragma once
// Division by a divisor known only at dispatch time, as a multiply and shifts (Granlund and
// Montgomery, "Division by invariant integers using multiplication", 1994). CPU Vulkan
// drivers run shader integer division one lane at a time; the multiply vectorises. The
// shader half is shaders/common/fastdiv.glsl; the three words travel in push constants.
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace vkg {

struct FastDivisor {
  uint32_t divisor = 1;
  uint32_t multiplier = 1;
  uint32_t shifts = 0;  // first shift | second shift << 8
};

inline FastDivisor fast_divisor(uint32_t d) {
  if (d == 0 || d > (1u << 31))
    throw std::invalid_argument("fast_divisor: divisor " + std::to_string(d) +
                                " outside 1 .. 2^31");
  uint32_t l = d == 1 ? 0 : 32 - std::countl_zero(d - 1);  // ceil(log2 d)
  uint64_t m = ((uint64_t(1) << 32) * ((uint64_t(1) << l) - d)) / d + 1;
  uint32_t s1 = l < 1 ? l : 1, s2 = l > 1 ? l - 1 : 0;
  return {d, static_cast<uint32_t>(m), s1 | s2 << 8};
}

// The shader's formula, for tests.
inline uint32_t fast_divide(uint32_t n, const FastDivisor& d) {
  uint32_t t = static_cast<uint32_t>((uint64_t(n) * d.multiplier) >> 32);
  return (t + ((n - t) >> (d.shifts & 255))) >> (d.shifts >> 8);
}

}  // namespace vkg
