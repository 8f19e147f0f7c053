#pragma once
// CPU references for nn/ops/concat.h: tensors are N x C_i x inner, PyTorch layout.
#include <cstdint>
#include <span>
#include <vector>

namespace vkg::nn::reference {

// cat(parts, dim=1); channels[i] is part i's C.
std::vector<double> concat_channels(const std::vector<std::span<const double>>& parts,
                                    std::span<const uint32_t> channels, uint32_t batch,
                                    uint32_t inner);
std::vector<std::vector<double>> split_channels(std::span<const double> whole,
                                                std::span<const uint32_t> channels, uint32_t batch,
                                                uint32_t inner);

std::vector<double> repeat_time(std::span<const double> x, uint32_t time);
std::vector<double> repeat_time_backward(std::span<const double> dy, uint32_t time);

}  // namespace vkg::nn::reference
