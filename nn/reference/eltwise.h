#pragma once
// CPU references for nn/ops/eltwise.h.
#include <span>
#include <vector>

namespace vkg::nn::reference {

std::vector<double> leaky_relu(std::span<const float> x, double slope);
// The gradient for dx; `prior` is added when accumulating (empty otherwise).
std::vector<double> leaky_relu_backward(std::span<const float> x, std::span<const float> dy,
                                        double slope, std::span<const float> prior = {});

}  // namespace vkg::nn::reference
