#include "tests/conformance/families.h"

namespace vkg::conformance {

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (auto family : {fill_cases, gemm_cases, eltwise_cases, conv_cases, batchnorm_cases,
                      interp_cases, concat_cases, loss_cases, optimizer_cases, skin_cases,
                      velocity_cases, raster_cases}) {
    auto more = family();
    cases.insert(cases.end(), std::make_move_iterator(more.begin()),
                 std::make_move_iterator(more.end()));
  }
  return cases;
}

}  // namespace vkg::conformance
