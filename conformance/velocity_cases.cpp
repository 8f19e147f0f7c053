// Frame-to-frame velocity and its backward (written and accumulating), over lengths 1, 2,
// 3, 7, 128 and odd row counts.
#include <cmath>

#include "conformance/families.h"
#include "conformance/placed.h"
#include "nn/ops/velocity.h"
#include "nn/reference/velocity.h"
#include "nn/reference/widen.h"

namespace vkg::conformance {
namespace {

using nn::reference::widen;

Result run_velocity(Device& device, uint32_t rows, uint32_t time, const Tolerance& tol) {
  std::vector<float> x = random_floats(size_t(rows) * time, rows + 7 * time);
  Placed gx(device, x, {rows, time}),
      gv(device, std::vector<float>(x.size(), 9.0f), {rows, time}, 4);
  Recording rec(device);
  nn::record_velocity(rec, gx.tensor(), gv.tensor());
  rec.submit();
  // One subtraction of two floats: scale by the larger operand.
  std::vector<double> scale(x.size());
  for (size_t i = 0; i < x.size(); ++i)
    scale[i] = i % time ? std::max(std::abs(x[i]), std::abs(x[i - 1])) : 0.0;
  return compare(gv.read(), nn::reference::velocity(widen(x), time), tol, scale);
}

Result run_velocity_backward(Device& device, uint32_t rows, uint32_t time, bool accumulate,
                             const Tolerance& tol) {
  std::vector<float> dv = random_floats(size_t(rows) * time, rows + 5 * time);
  std::vector<float> prior = random_floats(dv.size(), rows + 3 * time);
  Placed gdv(device, dv, {rows, time}, 2), gdx(device, prior, {rows, time}, 6);
  Recording rec(device);
  nn::record_velocity_backward(rec, gdv.tensor(), gdx.tensor(), accumulate);
  rec.submit();
  std::vector<double> want = nn::reference::velocity_backward(widen(dv), time);
  std::vector<double> scale(dv.size());
  for (size_t i = 0; i < dv.size(); ++i) {
    uint32_t t = uint32_t(i % time);
    scale[i] = (t >= 1 ? std::abs(dv[i]) : 0.0) + (t + 1 < time ? std::abs(dv[i + 1]) : 0.0);
    if (accumulate) {
      want[i] += prior[i];
      scale[i] += std::abs(prior[i]);
    }
  }
  return compare(gdx.read(), want, tol, scale);
}

}  // namespace

std::vector<Case> velocity_cases() {
  struct Shape {
    uint32_t rows, time;
  };
  const Tolerance tol{1e-7, 1e-6};
  std::vector<Case> cases;
  for (Shape s : {Shape{1, 1}, {3, 2}, {7, 3}, {13, 7}, {69, 128}, {33, 17}, {1, 129}}) {
    std::string name = std::to_string(s.rows) + "x" + std::to_string(s.time);
    cases.push_back({"velocity", name, tol, [s](Device& d, const Tolerance& t) {
                       return run_velocity(d, s.rows, s.time, t);
                     }});
    for (bool accumulate : {false, true})
      cases.push_back({"velocity_backward", name + (accumulate ? " accumulate" : ""), tol,
                       [s, accumulate](Device& d, const Tolerance& t) {
                         return run_velocity_backward(d, s.rows, s.time, accumulate, t);
                       }});
  }
  return cases;
}

}  // namespace vkg::conformance
