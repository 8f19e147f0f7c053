#pragma once
// CPU references for nn/ops/interp.h, in double: x is rows (N * C) x n_in.
#include <cstdint>
#include <span>
#include <vector>

namespace vkg::nn::reference {

std::vector<double> interpolate_linear(std::span<const double> x, uint32_t rows, uint32_t n_in,
                                       uint32_t n_out);
// Scatters each output gradient to its two sources (the plain transpose of the forward).
std::vector<double> interpolate_linear_backward(std::span<const double> dy, uint32_t rows,
                                                uint32_t n_in, uint32_t n_out);

}  // namespace vkg::nn::reference
