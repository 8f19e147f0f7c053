// LeakyReLU / ReLU forward and backward over lengths around the 256-wide workgroup and
// past the grid-stride cap (32 groups on a two-core CPU driver, 1024 on a GPU), with tensors at odd
// offsets (the kernels' float path) and quad-aligned ones (their vec4 path, with a float tail for
// lengths not a multiple of 4). The inputs end where their buffers end, so a texel view of them
// must take in a last texel the buffer only partly holds.
#include "conformance/families.h"
#include "conformance/placed.h"
#include "nn/ops/eltwise.h"
#include "nn/reference/eltwise.h"

namespace vkg::conformance {
namespace {

// Inputs kept away from 0, where the derivative jumps.
std::vector<float> away_from_zero(size_t n, uint32_t seed) {
  std::vector<float> x = random_floats(n, seed, -2.0f, 2.0f);
  for (float& v : x)
    if (v > -0.05f && v < 0.05f) v = v < 0 ? v - 0.05f : v + 0.05f;
  return x;
}

Result run_forward(Device& device, uint32_t n, float slope, bool quads, const Tolerance& tol) {
  std::vector<float> x = away_from_zero(n, n);
  // The output lives inside a larger buffer of guards; the input ends where its buffer does,
  // so its last texel may be a partial one.
  Placed gx(device, x, {n}, quads ? 4 : 5, 0),
      gy(device, std::vector<float>(n), {n}, quads ? 8 : 7);
  Recording rec(device);
  nn::record_leaky_relu(rec, gx.tensor(), gy.tensor(), slope);
  rec.submit();
  return compare(gy.read(), nn::reference::leaky_relu(x, slope), tol);
}

Result run_backward(Device& device, uint32_t n, float slope, bool accumulate, bool quads,
                    const Tolerance& tol) {
  std::vector<float> x = away_from_zero(n, n + 1);
  std::vector<float> dy = random_floats(n, n + 2);
  std::vector<float> prior = random_floats(n, n + 3);
  Placed gx(device, x, {n}, quads ? 4 : 7, 0), gdy(device, dy, {n}, quads ? 8 : 1, 0),
      gdx(device, prior, {n}, quads ? 12 : 2);
  Recording rec(device);
  nn::record_leaky_relu_backward(rec, gx.tensor(), gdy.tensor(), gdx.tensor(), slope, accumulate);
  rec.submit();
  std::span<const float> added =
      accumulate ? std::span<const float>(prior) : std::span<const float>();
  return compare(gdx.read(), nn::reference::leaky_relu_backward(x, dy, slope, added), tol);
}

}  // namespace

std::vector<Case> eltwise_cases() {
  std::vector<Case> cases;
  const Tolerance tol{1e-7, 1e-6};
  auto add = [&](uint32_t n, float slope, bool quads) {
    std::string name = "n=" + std::to_string(n) + " slope=" + std::to_string(slope) +
                       (quads ? " quad-aligned" : "");
    cases.push_back({"leaky_relu", name, tol, [n, slope, quads](Device& d, const Tolerance& t) {
                       return run_forward(d, n, slope, quads, t);
                     }});
    for (bool accumulate : {false, true})
      cases.push_back({"leaky_relu_backward", name + (accumulate ? " accumulate" : ""), tol,
                       [n, slope, accumulate, quads](Device& d, const Tolerance& t) {
                         return run_backward(d, n, slope, accumulate, quads, t);
                       }});
  };
  for (uint32_t n : {1u, 3u, 7u, 13u, 17u, 33u, 255u, 256u, 257u, 1000u, 300001u})
    for (float slope : {0.2f, 0.0f}) add(n, slope, false);
  for (uint32_t n : {3u, 257u, 1000u, 300001u, 300004u})
    for (float slope : {0.2f, 0.0f}) add(n, slope, true);
  return cases;
}

}  // namespace vkg::conformance
