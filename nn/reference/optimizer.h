#pragma once
// CPU references for nn/ops/optimizer.h, in double, updating in place; `step` counts from 1.
#include <cstdint>
#include <span>

#include "nn/ops/optimizer.h"

namespace vkg::nn::reference {

void adam_step(std::span<double> params, std::span<const double> grads, std::span<double> m,
               std::span<double> v, uint32_t step, const AdamOptions& options);
void sgd_step(std::span<double> params, std::span<const double> grads, std::span<double> buffer,
              uint32_t step, const SgdOptions& options);

}  // namespace vkg::nn::reference
