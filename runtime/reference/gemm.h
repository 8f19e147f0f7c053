#pragma once
// CPU reference for runtime/gemm.h, accumulating in double.
#include <span>
#include <vector>

#include "runtime/gemm.h"

namespace vkg::reference {

// Returns the full C buffer after the GEMM (same layout as `c`). When `magnitude` is given
// it receives |alpha| * sum_k |a||b| + |beta * c| per output element (the scale of the
// rounding error), and 0 elsewhere.
std::vector<double> gemm(const GemmShape& shape, std::span<const float> a, std::span<const float> b,
                         std::span<const float> c, std::vector<double>* magnitude = nullptr);

}  // namespace vkg::reference
