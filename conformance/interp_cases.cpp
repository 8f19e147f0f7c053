// Linear interpolation along time, forward and backward (written and accumulated), up and
// down over awkward lengths, including 1 -> n, n -> 1 and the network's 64 -> 128.
#include <cmath>

#include "conformance/families.h"
#include "conformance/placed.h"
#include "nn/ops/interp.h"
#include "nn/reference/interp.h"
#include "nn/reference/widen.h"

namespace vkg::conformance {
namespace {

using nn::reference::widen;

struct InterpShape {
  uint32_t batch, channels, n_in, n_out;
  uint32_t rows() const { return batch * channels; }
  std::string name() const {
    return std::to_string(batch) + "x" + std::to_string(channels) + " " + std::to_string(n_in) +
           "->" + std::to_string(n_out);
  }
};

Result run_forward(Device& device, const InterpShape& s, const Tolerance& tol) {
  std::vector<float> x = random_floats(size_t(s.rows()) * s.n_in, s.n_in * 31 + s.n_out);
  Placed gx(device, x, {s.batch, s.channels, s.n_in}),
      gy(device, std::vector<float>(size_t(s.rows()) * s.n_out), {s.batch, s.channels, s.n_out}, 6);
  Recording rec(device);
  nn::record_interpolate_linear(rec, gx.tensor(), gy.tensor());
  rec.submit();
  return compare(gy.read(), nn::reference::interpolate_linear(widen(x), s.rows(), s.n_in, s.n_out),
                 tol);
}

Result run_backward(Device& device, const InterpShape& s, bool accumulate, const Tolerance& tol) {
  std::vector<float> dy = random_floats(size_t(s.rows()) * s.n_out, s.n_in * 17 + s.n_out);
  std::vector<float> prior = random_floats(size_t(s.rows()) * s.n_in, s.n_in + 5);
  Placed gdy(device, dy, {s.batch, s.channels, s.n_out}),
      gdx(device, prior, {s.batch, s.channels, s.n_in}, 1);
  Recording rec(device);
  nn::record_interpolate_linear_backward(rec, gdy.tensor(), gdx.tensor(), accumulate);
  rec.submit();
  std::vector<double> want =
      nn::reference::interpolate_linear_backward(widen(dy), s.rows(), s.n_in, s.n_out);
  // Each dx sums several weighted dy: judge it against the sum of |dy| it gathers.
  std::vector<double> ones(dy.size());
  for (size_t i = 0; i < dy.size(); ++i) ones[i] = std::abs(dy[i]);
  std::vector<double> scale =
      nn::reference::interpolate_linear_backward(ones, s.rows(), s.n_in, s.n_out);
  for (size_t i = 0; i < want.size() && accumulate; ++i) {
    want[i] += prior[i];
    scale[i] += std::abs(prior[i]);
  }
  return compare(gdx.read(), want, tol, scale);
}

}  // namespace

std::vector<Case> interp_cases() {
  const std::vector<InterpShape> shapes = {{1, 1, 1, 1},     {1, 3, 1, 7},      {3, 1, 2, 4},
                                           {3, 13, 7, 2},    {1, 257, 64, 128}, {3, 32, 65, 64},
                                           {1, 13, 128, 65}, {3, 3, 2, 1},      {1, 32, 128, 7},
                                           {3, 13, 7, 128},  {1, 1, 64, 1},     {3, 257, 2, 65}};
  const Tolerance tol{1e-6, 1e-5};
  std::vector<Case> cases;
  for (const InterpShape& s : shapes) {
    cases.push_back({"interpolate_linear", s.name(), tol,
                     [s](Device& d, const Tolerance& t) { return run_forward(d, s, t); }});
    for (bool accumulate : {false, true})
      cases.push_back({"interpolate_linear_backward", s.name() + (accumulate ? " accumulate" : ""),
                       tol, [s, accumulate](Device& d, const Tolerance& t) {
                         return run_backward(d, s, accumulate, t);
                       }});
  }
  return cases;
}

}  // namespace vkg::conformance
