// Adam and SGD: ONE recording replayed for 10 steps, with new gradients written into the
// gradient buffer before each submit (as the training loop writes a batch), against 10
// steps of the double reference. Parameters, moments and momentum buffers are compared.
#include <array>
#include <cmath>

#include "conformance/families.h"
#include "conformance/placed.h"
#include "nn/ops/optimizer.h"
#include "nn/reference/optimizer.h"
#include "nn/reference/widen.h"

namespace vkg::conformance {
namespace {

using nn::reference::widen;

constexpr uint32_t kSteps = 10;

std::vector<float> gradient(uint32_t n, uint32_t step) {
  return random_floats(n, 1000 + step);
}

// Parameters, gradients and moments share one buffer, as the flat buffers of a model
// might: the four views are disjoint. Quad-aligned, every view starts on a multiple of four
// floats (the kernel's vec4 path, with a float tail when n is not a multiple of four);
// otherwise the starts fall on different residues (the float path).
Result run_adam(Device& device, uint32_t n, bool quad_aligned, const nn::AdamOptions& options,
                const Tolerance& tol) {
  uint32_t s = (n + 3) / 4 * 4 + 4;
  std::array<uint32_t, 4> at = quad_aligned
                                   ? std::array<uint32_t, 4>{4, 4 + s, 4 + 2 * s, 4 + 3 * s}
                                   : std::array<uint32_t, 4>{1, n + 2, 2 * n + 2, 3 * n + 3};
  std::vector<float> params = random_floats(n, n);
  std::vector<float> all(at[3] + size_t(n) + 3, 0.0f);
  std::copy(params.begin(), params.end(), all.begin() + at[0]);
  Placed flat(device, all, {uint32_t(all.size())}, 0, 0);
  nn::Tensor whole = flat.tensor();
  nn::Tensor p(*whole.buffer, {n}, at[0]), g(*whole.buffer, {n}, at[1]),
      m(*whole.buffer, {n}, at[2]), v(*whole.buffer, {n}, at[3]);
  nn::Adam adam(device, options);
  Recording rec(device);
  adam.record(rec, p, g, m, v);

  // A parameter that crosses 0 carries the rounding of the steps that moved it: each element
  // is judged against |p0| + sum |step|, and m against the same recurrence on |g|.
  std::vector<double> rp = widen(params), rm(n, 0.0), rv(n, 0.0);
  std::vector<double> p_scale(n), m_scale(n, 0.0);
  for (uint32_t i = 0; i < n; ++i) p_scale[i] = std::abs(rp[i]);
  for (uint32_t step = 1; step <= kSteps; ++step) {
    std::vector<float> grad = gradient(n, step);
    flat.write(grad, g.offset);
    adam.advance();
    rec.submit();
    std::vector<double> before = rp;
    nn::reference::adam_step(rp, widen(grad), rm, rv, step, options);
    for (uint32_t i = 0; i < n; ++i) {
      p_scale[i] += std::abs(rp[i] - before[i]);
      double g_abs = std::abs(grad[i]) + options.weight_decay * std::abs(before[i]);
      m_scale[i] = options.beta1 * m_scale[i] + (1 - options.beta1) * g_abs;
    }
  }
  std::vector<float> got = flat.read();
  auto slice = [&](const nn::Tensor& t) {
    return std::vector<float>(got.begin() + t.offset, got.begin() + t.offset + n);
  };
  Result r = compare(slice(p), rp, tol, p_scale);
  r.merge(compare(slice(m), rm, tol, m_scale));
  r.merge(compare(slice(v), rv, tol));
  return r;
}

Result run_sgd(Device& device, uint32_t n, const nn::SgdOptions& options, const Tolerance& tol) {
  std::vector<float> params = random_floats(n, n + 1);
  Placed gp(device, params, {n}, 2), gg(device, std::vector<float>(n), {n}, 3),
      gb(device, std::vector<float>(n, 123.0f), {n}, 1);  // the first step must not read b
  nn::Sgd sgd(device, options);
  Recording rec(device);
  if (options.momentum != 0.0)
    sgd.record(rec, gp.tensor(), gg.tensor(), gb.tensor());
  else
    sgd.record(rec, gp.tensor(), gg.tensor());
  // Scales as for Adam: |p0| + sum |step| for p, the momentum recurrence on |g| for b.
  std::vector<double> rp = widen(params), rb(n, 0.0);
  std::vector<double> p_scale(n), b_scale(n, 0.0);
  for (uint32_t i = 0; i < n; ++i) p_scale[i] = std::abs(rp[i]);
  for (uint32_t step = 1; step <= kSteps; ++step) {
    std::vector<float> grad = gradient(n, step);
    gg.write(grad);
    sgd.advance();
    rec.submit();
    std::vector<double> before = rp;
    nn::reference::sgd_step(rp, widen(grad), rb, step, options);
    for (uint32_t i = 0; i < n; ++i) {
      double g_abs = std::abs(grad[i]) + options.weight_decay * std::abs(before[i]);
      b_scale[i] = (step == 1 ? 0.0 : options.momentum * b_scale[i]) + g_abs;
      p_scale[i] += std::abs(rp[i] - before[i]);
    }
  }
  Result r = compare(gp.read(), rp, tol, p_scale);
  if (options.momentum != 0.0) r.merge(compare(gb.read(), rb, tol, b_scale));
  return r;
}

}  // namespace

std::vector<Case> optimizer_cases() {
  // fp32 rounding of these sums stays below 1e-6 of their scale (observed 1-4e-7); 1e-5
  // leaves room for other devices yet fails a changed epsilon or a dropped term.
  const Tolerance tol{1e-7, 1e-5};
  std::vector<Case> cases;
  struct AdamCase {
    const char* name;
    nn::AdamOptions options;
  };
  const AdamCase adams[] = {{"defaults", {}},
                            {"lr=1e-4 betas=0.5,0.999", {1e-4, 0.5, 0.999, 1e-8, 0.0}},
                            {"weight_decay=0.01", {1e-3, 0.9, 0.999, 1e-8, 0.01}}};
  for (uint32_t n : {1u, 257u, 100003u, 100004u})
    for (bool quads : {false, true})
      for (const AdamCase& a : adams) {
        nn::AdamOptions options = a.options;
        cases.push_back({"adam",
                         "n=" + std::to_string(n) + (quads ? " quad-aligned " : " ") + a.name, tol,
                         [n, quads, options](Device& d, const Tolerance& t) {
                           return run_adam(d, n, quads, options, t);
                         }});
      }
  struct SgdCase {
    const char* name;
    nn::SgdOptions options;
  };
  const SgdCase sgds[] = {{"momentum=0", {0.1, 0.0, 0.0}},
                          {"momentum=0.9", {0.05, 0.9, 0.0}},
                          {"momentum=0.5 weight_decay=0.1", {0.05, 0.5, 0.1}}};
  for (uint32_t n : {1u, 257u, 100003u})
    for (const SgdCase& s : sgds) {
      nn::SgdOptions options = s.options;
      cases.push_back(
          {"sgd", "n=" + std::to_string(n) + " " + s.name, tol,
           [n, options](Device& d, const Tolerance& t) { return run_sgd(d, n, options, t); }});
    }
  return cases;
}

}  // namespace vkg::conformance
