#pragma once
// 3 x 3 rotations for the interchange tests: the elementary ones and their product, to build the
// Z-X-Y chains BVH stores and compare with what the code under test computes.
#include <cmath>

#include "interchange/rotation.h"

namespace vkg::interchange::test {

inline Matrix3 product(const Matrix3& a, const Matrix3& b) {
  Matrix3 m{};
  for (size_t r = 0; r < 3; ++r)
    for (size_t c = 0; c < 3; ++c)
      for (size_t k = 0; k < 3; ++k) m[3 * r + c] += a[3 * r + k] * b[3 * k + c];
  return m;
}

// The rotation by `radians` about the axis 'X', 'Y' or 'Z'.
inline Matrix3 rotation_about(char axis, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  if (axis == 'X') return {1, 0, 0, 0, c, -s, 0, s, c};
  if (axis == 'Y') return {c, 0, s, 0, 1, 0, -s, 0, c};
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

}  // namespace vkg::interchange::test
