#pragma once
// Each kernel family's cases; registry.cpp concatenates them.
#include <vector>

#include "conformance/conformance.h"

namespace vkg::conformance {

std::vector<Case> conv_cases();
std::vector<Case> fill_cases();
std::vector<Case> gemm_cases();
std::vector<Case> eltwise_cases();
std::vector<Case> batchnorm_cases();
std::vector<Case> interp_cases();
std::vector<Case> concat_cases();
std::vector<Case> loss_cases();
std::vector<Case> optimizer_cases();
std::vector<Case> skin_cases();
std::vector<Case> velocity_cases();
std::vector<Case> raster_cases();
std::vector<Case> yuv420_cases();

}  // namespace vkg::conformance
