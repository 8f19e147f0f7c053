// GEMM over awkward shapes: every size around the 4/8/16 tile edges in M, N and K, both
// transposes, alpha/beta, padded leading dimensions, batches with offsets, and exact
// small-integer products.
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <vector>

#include "conformance/families.h"
#include "runtime/gemm.h"
#include "runtime/reference/gemm.h"

namespace vkg::conformance {
namespace {

enum class Inputs { Random, SmallInts };

size_t operand_size(uint32_t offset, uint32_t batch, uint32_t stride, uint32_t rows, uint32_t ld) {
  return size_t(offset) + size_t(batch - 1) * stride + size_t(rows) * ld;
}

Result run_gemm(Device& device, GemmShape s, Inputs inputs, const Tolerance& tol, uint32_t seed,
                const std::optional<GemmPlan>& forced = std::nullopt) {
  uint32_t lda = s.lda ? s.lda : (s.trans_a ? s.m : s.k);
  uint32_t ldb = s.ldb ? s.ldb : (s.trans_b ? s.k : s.n);
  uint32_t ldc = s.ldc ? s.ldc : s.n;
  size_t na = operand_size(s.offset_a, s.batch, s.stride_a, s.trans_a ? s.k : s.m, lda);
  size_t nb = operand_size(s.offset_b, s.batch, s.stride_b, s.trans_b ? s.n : s.k, ldb);
  size_t nc = operand_size(s.offset_c, s.batch, s.stride_c, s.m, ldc);
  auto make = [&](size_t n, uint32_t salt) {
    return inputs == Inputs::SmallInts ? random_small_ints(n, seed + salt)
                                       : random_floats(n, seed + salt);
  };
  std::vector<float> a = make(na, 1), b = make(nb, 2), c = make(nc + 5, 3);  // 5 past C
  if (s.beta == 0.0f)  // beta == 0 must not read C: poison it
    for (float& x : c) x = std::numeric_limits<float>::quiet_NaN();

  Buffer ga = Buffer::of<float>(device, a), gb = Buffer::of<float>(device, b),
         gc = Buffer::of<float>(device, c);
  Recording rec(device);
  std::optional<GemmPlan> plan = forced;
  if (plan) {  // keep the forced tile, with the vector loads this shape allows
    GemmPlan natural = plan_gemm(device, s, ga, gb);
    plan->vec_a = plan->texel && natural.vec_a;
    plan->vec_b = plan->texel && natural.vec_b;
  }
  record_gemm(rec, s, ga, gb, gc, {}, plan ? &*plan : nullptr);
  rec.submit();
  std::vector<float> got = gc.download<float>();

  std::vector<double> scale;
  std::vector<double> want = reference::gemm(s, a, b, c, &scale);
  // Compare the output matrix; every other float of C's buffer (offset, padded leading
  // dimension, gaps between batches) must keep its bits (NaN stays NaN).
  std::vector<float> got_c;
  std::vector<double> want_c, scale_c;
  std::vector<bool> in_c(got.size(), false);
  for (uint32_t batch = 0; batch < s.batch; ++batch)
    for (uint32_t i = 0; i < s.m; ++i)
      for (uint32_t j = 0; j < s.n; ++j) {
        size_t at = s.offset_c + size_t(batch) * s.stride_c + size_t(i) * ldc + j;
        got_c.push_back(got[at]);
        want_c.push_back(want[at]);
        scale_c.push_back(scale[at]);
        in_c[at] = true;
      }
  Result r = compare(got_c, want_c, tol, scale_c);
  for (size_t at = 0; at < got.size(); ++at)
    if (!in_c[at] && std::bit_cast<uint32_t>(got[at]) != std::bit_cast<uint32_t>(c[at])) {
      r.failures += 1;
      r.first_failure = "float " + std::to_string(at) + " of C's buffer, outside C, changed to " +
                        std::to_string(got[at]);
      break;
    }
  return r;
}

std::string describe(const GemmShape& s) {
  std::string text = "m=" + std::to_string(s.m) + " n=" + std::to_string(s.n) +
                     " k=" + std::to_string(s.k) + " ta=" + std::to_string(s.trans_a) +
                     " tb=" + std::to_string(s.trans_b);
  if (s.alpha != 1.0f || s.beta != 0.0f)
    text += " alpha=" + std::to_string(s.alpha) + " beta=" + std::to_string(s.beta);
  if (s.batch > 1) text += " batch=" + std::to_string(s.batch);
  if (s.lda || s.ldb || s.ldc) text += " padded";
  return text;
}

}  // namespace

std::vector<Case> gemm_cases() {
  const uint32_t sizes[] = {1, 3, 7, 13, 17, 33, 64, 65, 129};
  // fp32 rounding of these sums stays below 1e-6 of their scale (observed 1-4e-7); 1e-5
  // leaves room for other devices yet fails a changed epsilon or a dropped term.
  const Tolerance tol{1e-7, 1e-5};
  std::vector<Case> cases;
  uint32_t seed = 100;
  auto add = [&](const std::string& kernel, GemmShape s, Inputs inputs, Tolerance t) {
    uint32_t case_seed = seed++;
    cases.push_back(
        {kernel, describe(s), t, [s, inputs, case_seed](Device& d, const Tolerance& tl) {
           return run_gemm(d, s, inputs, tl, case_seed);
         }});
  };
  for (int ta = 0; ta < 2; ++ta)
    for (int tb = 0; tb < 2; ++tb) {
      for (uint32_t m : sizes)
        for (uint32_t n : sizes)
          for (uint32_t k : {1u, 13u, 65u})
            add("gemm", {m, n, k, bool(ta), bool(tb)}, Inputs::Random, tol);
      for (uint32_t k : sizes)
        for (auto [m, n] : {std::pair{7u, 33u}, {64u, 65u}, {129u, 17u}, {64u, 64u}})
          add("gemm", {m, n, k, bool(ta), bool(tb)}, Inputs::Random, tol);
      // alpha and beta, including beta with C read back.
      for (auto [m, n, k] : {std::tuple{17u, 33u, 65u}, {64u, 64u, 64u}, {3u, 129u, 7u}}) {
        GemmShape s{m, n, k, bool(ta), bool(tb)};
        s.alpha = 1.5f;
        s.beta = -0.5f;
        add("gemm", s, Inputs::Random, tol);
        s.alpha = -2.0f;
        s.beta = 1.0f;
        add("gemm", s, Inputs::Random, tol);
      }
      // Padded leading dimensions (aligned and not), batches with offsets and strides.
      for (uint32_t pad : {3u, 4u}) {
        GemmShape s{33, 65, 17, bool(ta), bool(tb)};
        s.lda = (ta ? s.m : s.k) + pad;
        s.ldb = (tb ? s.k : s.n) + pad;
        s.ldc = s.n + pad;
        s.batch = 3;
        s.offset_a = pad * 4;
        s.offset_b = pad * 8;
        s.offset_c = pad;
        s.stride_a = s.lda * (ta ? s.k : s.m) + pad * 4;
        s.stride_b = s.ldb * (tb ? s.n : s.k) + pad * 4;
        s.stride_c = s.ldc * s.m + pad;
        s.beta = 0.25f;
        add("gemm", s, Inputs::Random, tol);
      }
      // Small integers: every product and partial sum is exact in float32.
      for (auto [m, n, k] :
           {std::tuple{13u, 17u, 33u}, {64u, 65u, 129u}, {1u, 1u, 1u}, {129u, 64u, 8u}})
        add("gemm_exact", {m, n, k, bool(ta), bool(tb)}, Inputs::SmallInts, Tolerance{0, 0});
    }
  // Every kernel variant, whatever this device would choose: the GPU tile, the big and
  // small CPU tiles, an odd local size with x along the columns and along the rows, and the
  // storage-buffer fallback. (The shapes above take the CPU's tiny, small and big tiles both
  // ways on a CPU driver.) Each plan runs every operand load of gemm_matrix.glsl: A and B each
  // as stored and transposed, each with one-float and four-float fetches. The loads of A and B
  // are independent, so four pipelines a plan pair them up and cover all eight; a pipeline is
  // a compile (seconds for the big tiles), a shape is not, so each pairing gets every edge
  // shape. Shapes with no dimension a multiple of 4 give no four-float fetches; the shapes of
  // a pairing give the same fetches, so one pipeline serves them all.
  struct Pairing {
    bool trans_a, trans_b;
    std::vector<std::tuple<uint32_t, uint32_t, uint32_t>> shapes;  // m, n, k
  };
  const Pairing pairings[] = {
      // A stored (k odd: one float), B stored (n odd: one float).
      {false, false, {{1, 1, 1}, {7, 13, 3}, {17, 65, 33}, {129, 63, 65}}},
      // A stored, B transposed, both with four-float fetches along k (k % 4 == 0).
      {false, true, {{1, 1, 4}, {7, 13, 8}, {17, 65, 32}, {129, 64, 64}, {64, 129, 8}}},
      // A transposed (m % 4 == 0), B stored (n % 4 == 0): four-float fetches along m and n.
      {true, false, {{4, 4, 1}, {8, 12, 3}, {64, 128, 65}, {128, 64, 33}}},
      // A transposed (m odd), B transposed (k odd): one float each.
      {true, true, {{1, 1, 1}, {7, 13, 3}, {17, 65, 33}, {129, 64, 65}}},
  };
  const std::pair<const char*, GemmPlan> plans[] = {
      {"gpu4x4", {true, false, false, {4, 4, 8, 16, 16}}},
      {"cpu16x16", {true, false, false, {16, 16, 8, 16, 8}}},
      {"cpu16x8", {true, false, false, {16, 8, 8, 8, 2}}},
      {"tile8x12k4", {true, false, false, {8, 12, 4, 3, 5}}},
      {"tile8x12k4_rows_x", {true, false, false, {8, 12, 4, 5, 3, true}}},
      {"ssbo", {false, false, false, {8, 8, 8, 8, 8}}},
  };
  for (const auto& [plan_name, plan] : plans)
    for (const Pairing& pairing : pairings)
      for (auto [m, n, k] : pairing.shapes) {
        GemmShape s{m, n, k, pairing.trans_a, pairing.trans_b};
        s.beta = 0.5f;
        uint32_t case_seed = seed++;
        GemmPlan p = plan;
        cases.push_back({std::string("gemm_") + plan_name, describe(s), tol,
                         [s, p, case_seed](Device& d, const Tolerance& tl) {
                           return run_gemm(d, s, Inputs::Random, tl, case_seed, p);
                         }});
      }
  // A CPU driver's small tile with x along the rows: outputs narrower than the lanes' columns,
  // two and one invocations high, with the 2^20 multiply-adds that lift them off the tiny
  // tile.
  add("gemm", {256, 33, 129}, Inputs::Random, tol);
  add("gemm", {512, 8, 256}, Inputs::Random, tol);
  // Large enough to take the big CPU tile and several workgroups in both directions.
  add("gemm", {300, 520, 96}, Inputs::Random, tol);
  add("gemm", {256, 512, 64, true, true}, Inputs::Random, tol);
  return cases;
}

}  // namespace vkg::conformance
