#pragma once
// float -> double copies of kernel inputs, for the double-precision references.
#include <span>
#include <vector>

namespace vkg::nn::reference {

inline std::vector<double> widen(std::span<const float> x) {
  return std::vector<double>(x.begin(), x.end());
}

}  // namespace vkg::nn::reference
