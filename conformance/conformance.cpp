#include "conformance/conformance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <utility>

namespace vkg::conformance {

std::string Tolerance::str() const {
  char text[64];
  std::snprintf(text, sizeof(text), "%.0e rel + %.0e abs", rel, abs);
  return text;
}

void Result::merge(const Result& other) {
  if (first_failure.empty()) first_failure = other.first_failure;
  elements += other.elements;
  failures += other.failures;
  max_abs = std::max(max_abs, other.max_abs);
  max_rel = std::max(max_rel, other.max_rel);
}

Result compare(std::span<const float> gpu, std::span<const double> ref, const Tolerance& tol,
               std::span<const double> scale) {
  Result r;
  if (gpu.size() != ref.size()) {
    r.failures = 1;
    r.first_failure =
        "size " + std::to_string(gpu.size()) + " vs reference " + std::to_string(ref.size());
    return r;
  }
  double floor = tol.rel > 0 ? tol.abs / tol.rel : 1.0;
  for (size_t i = 0; i < gpu.size(); ++i) {
    double s = scale.empty() ? std::abs(ref[i]) : scale[i];
    double err = std::abs(double(gpu[i]) - ref[i]);
    bool ok = std::isfinite(gpu[i]) && err <= tol.abs + tol.rel * s;
    if (!std::isfinite(err)) err = INFINITY;
    r.max_abs = std::max(r.max_abs, err);
    r.max_rel = std::max(r.max_rel, err / std::max(s, floor));
    if (!ok && r.failures++ == 0) {
      char text[160];
      std::snprintf(text, sizeof(text), "element %zu: gpu %.9g, reference %.9g (scale %.3g)", i,
                    double(gpu[i]), ref[i], s);
      r.first_failure = text;
    }
  }
  r.elements = gpu.size();
  return r;
}

namespace {

std::vector<std::string>& guard_damage() {
  static std::vector<std::string> damage;
  return damage;
}

}  // namespace

void check_guards(const Buffer& buffer, size_t begin, size_t end, const std::string& what) {
  std::vector<float> all = buffer.download<float>();
  uint32_t guard_bits;
  std::memcpy(&guard_bits, &kGuard, 4);
  for (size_t i = 0; i < all.size(); ++i) {
    if (i >= begin && i < end) continue;
    uint32_t bits;
    std::memcpy(&bits, &all[i], 4);
    if (bits != guard_bits) {
      char text[160];
      std::snprintf(text, sizeof(text), "guard float %zu of %s (tensor at [%zu, %zu)) is %.9g", i,
                    what.c_str(), begin, end, double(all[i]));
      guard_damage().push_back(text);
      return;
    }
  }
}

std::vector<std::string> take_guard_damage() {
  return std::exchange(guard_damage(), {});
}

std::vector<KernelSummary> run_cases(Device& device, const std::string& filter) {
  std::vector<KernelSummary> summaries;
  std::map<std::string, size_t> index;
  for (const Case& c : all_cases()) {
    if (!filter.empty() && c.kernel.find(filter) == std::string::npos &&
        c.name.find(filter) == std::string::npos)
      continue;
    auto [it, fresh] = index.emplace(c.kernel, summaries.size());
    if (fresh) summaries.push_back({c.kernel, 0, 0, {}, c.tolerance, {}});
    KernelSummary& s = summaries[it->second];
    Result r;
    try {
      r = c.run(device, c.tolerance);
    } catch (const std::exception& e) {
      r.failures = 1;
      r.first_failure = std::string("threw: ") + e.what();
    }
    ++s.cases;
    if (!r.passed()) {
      ++s.failed_cases;
      s.failures.push_back(c.name + ": " +
                           (r.first_failure.empty() ? "no elements compared" : r.first_failure));
    }
    s.worst.merge(r);
  }
  return summaries;
}

void print_table(const std::vector<KernelSummary>& summaries) {
  std::printf("%-34s %6s %12s %12s  %-22s %s\n", "kernel", "cases", "max abs err", "max rel err",
              "tolerance", "result");
  for (const KernelSummary& s : summaries) {
    std::printf(
        "%-34s %6zu %12.3e %12.3e  %-22s %s\n", s.kernel.c_str(), s.cases, s.worst.max_abs,
        s.worst.max_rel, s.tolerance.str().c_str(),
        s.failed_cases ? ("FAIL (" + std::to_string(s.failed_cases) + ")").c_str() : "pass");
    for (size_t i = 0; i < std::min<size_t>(s.failures.size(), 5); ++i)
      std::printf("    %s\n", s.failures[i].c_str());
  }
}

std::vector<float> random_floats(size_t n, uint32_t seed, float lo, float hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

std::vector<float> random_small_ints(size_t n, uint32_t seed, int lo, int hi) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dist(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(dist(rng));
  return v;
}

}  // namespace vkg::conformance
