#pragma once
// CPU references for nn/ops/velocity.h, in double: x is rows x time.
#include <cstdint>
#include <span>
#include <vector>

namespace vkg::nn::reference {

std::vector<double> velocity(std::span<const double> x, uint32_t time);
// The plain transpose of the forward map.
std::vector<double> velocity_backward(std::span<const double> dv, uint32_t time);

}  // namespace vkg::nn::reference
