#include "conformance/families.h"

namespace vkg::conformance {

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (auto family : {fill_cases, gemm_cases, eltwise_cases, conv_cases, batchnorm_cases,
                      interp_cases, concat_cases, loss_cases, optimizer_cases, skin_cases,
                      velocity_cases, raster_cases, yuv420_cases}) {
    auto more = family();
    cases.insert(cases.end(), std::make_move_iterator(more.begin()),
                 std::make_move_iterator(more.end()));
  }
  // Every case also fails on damaged guards (reported while its tensors are released).
  for (Case& c : cases)
    c.run = [run = std::move(c.run)](Device& device, const Tolerance& tol) {
      take_guard_damage();
      Result r = run(device, tol);
      std::vector<std::string> damage = take_guard_damage();
      if (!damage.empty()) {
        r.failures += damage.size();
        r.first_failure = damage.front() + (r.first_failure.empty() ? "" : "; " + r.first_failure);
      }
      return r;
    };
  return cases;
}

}  // namespace vkg::conformance
