#pragma once
// The GPU-vs-CPU conformance suite as a library: each kernel family registers cases that
// run its GPU kernel and a double-precision CPU reference on the same inputs and compare.
// Used by the GoogleTest suite (tests/conformance) and by `vkgesture conformance`.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "runtime/buffer.h"
#include "runtime/device.h"

namespace vkg::conformance {

// An element passes when |gpu - ref| <= abs + rel * scale, where scale is |ref| or, for
// sums of products, the sum of the magnitudes of the terms (so cancellation is judged by
// the rounding error it really carries).
struct Tolerance {
  double abs = 1e-6;
  double rel = 1e-4;
  std::string str() const;
};

struct Result {
  size_t elements = 0;
  size_t failures = 0;
  double max_abs = 0;  // max |gpu - ref|
  double max_rel = 0;  // max |gpu - ref| / max(scale, abs / rel)
  std::string first_failure;
  bool passed() const { return failures == 0 && elements > 0; }
  void merge(const Result& other);
};

Result compare(std::span<const float> gpu, std::span<const double> ref, const Tolerance& tol,
               std::span<const double> scale = {});

struct Case {
  std::string kernel;  // "gemm", "leaky_relu_backward", ...
  std::string name;    // the shape, "m=13 n=65 k=7 ta=1 tb=0"
  Tolerance tolerance;
  std::function<Result(Device&, const Tolerance&)> run;
};

std::vector<Case> all_cases();

struct KernelSummary {
  std::string kernel;
  size_t cases = 0;
  size_t failed_cases = 0;
  Result worst;
  Tolerance tolerance;
  std::vector<std::string> failures;  // "case: first failing element"
};

// Runs every case whose kernel or name contains `filter` (all when empty), grouped by kernel.
std::vector<KernelSummary> run_cases(Device& device, const std::string& filter);
void print_table(const std::vector<KernelSummary>& summaries);

// Guards: the floats around each test tensor inside its buffer hold kGuard, a value no
// kernel produces; check_guards() reports (to the running case, which then fails) any
// guard of `buffer` outside the tensor's elements [begin, end) that no longer holds it.
// A case that writes past its output, or into an input, fails even when the tensor
// itself compares equal.
constexpr float kGuard = -7777.25f;
void check_guards(const Buffer& buffer, size_t begin, size_t end, const std::string& what);
// The damage reported since the last call, one line each (cleared by the call).
std::vector<std::string> take_guard_damage();

// Deterministic inputs.
std::vector<float> random_floats(size_t n, uint32_t seed, float lo = -1.0f, float hi = 1.0f);
std::vector<float> random_small_ints(size_t n, uint32_t seed, int lo = -4, int hi = 4);

}  // namespace vkg::conformance
