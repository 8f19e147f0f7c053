// GEMM GFLOP/s on the device, for cube sizes and the model's shapes (vkgesture-baselines
// sets Eigen on the host CPU beside them).
#include <string>

#include "runtime/gemm.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

void run_device(benchmark::State& state, GemmRow row) {
  Device& dev = device();
  GemmShape shape{row.m, row.n, row.k, row.trans_a, row.trans_b};
  Buffer a(dev, uint64_t(row.m) * row.k * 4), b(dev, uint64_t(row.k) * row.n * 4),
      c(dev, uint64_t(row.m) * row.n * 4);
  Recording fill(dev);
  fill.fill(a, 0x3c23d70a);  // 0.01f: finite values keep the timing honest
  fill.fill(b, 0x3c23d70a);
  fill.submit();
  Recording rec(dev);
  record_gemm(rec, shape, a, b, c);
  rec.submit();  // first run compiles the pipeline
  for (auto _ : state) rec.submit();
  state.counters["GFLOP/s"] = rate(double(shape.flops()) * 1e-9);
}

}  // namespace

std::span<const GemmRow> gemm_rows() {
  static const GemmRow rows[] = {
      {"256^3", 256, 256, 256, false, false},
      {"1024^3", 1024, 1024, 1024, false, false},
      {"2048^3", 2048, 2048, 2048, false, false},
      {"1024^3 A^T", 1024, 1024, 1024, true, false},
      {"1024^3 B^T", 1024, 1024, 1024, false, true},
      {"model m256 n2048 k768", 256, 2048, 768, false, false},
      {"model m256 n2048 k1536 B^T", 256, 2048, 1536, false, true},
  };
  return rows;
}

void register_gemm_benchmarks() {
  for (const GemmRow& row : gemm_rows()) {
    std::string ours = std::string("gemm/vulkan/") + row.name;
    benchmark::RegisterBenchmark(ours.c_str(), run_device, row)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    add_comparison({std::string("gemm ") + row.name, ours, "", "GFLOP/s"});
  }
}

}  // namespace vkg::bench
