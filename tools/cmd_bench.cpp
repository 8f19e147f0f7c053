// vkgesture bench: the GPU rows a user runs on their driver, then the comparison table
// (tools/bench/bench.cpp). Eigen and PyTorch, which need host-specific code or Python, are
// vkgesture-baselines' rows (tools/baselines/).
#include "tools/bench/bench.h"
#include "tools/commands.h"

namespace vkg::cli {

void add_bench(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "Benchmarks: one table, each row beside its baseline");
  bench::add_bench_options(*cmd, bench::register_device_benchmarks);
}

}  // namespace vkg::cli
