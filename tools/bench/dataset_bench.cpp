// The dataset's cost: seconds to load a 3-minute speaker folder (decoding, speech features,
// motion validation, PCA, statistics, normalised windows) made by make-speaker beforehand
// (target: at most 2 s).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "body/procedural.h"
#include "speaker/dataset.h"
#include "synthetic/synthetic.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

void run_dataset_load(benchmark::State& state) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("vkg_bench_dataset_" + std::to_string(getpid()));
  synthetic::SpeakerOptions options;
  options.out = dir;
  options.minutes = 3;
  options.seed = 1;
  synthetic::make_speaker(options);
  const body::Model model = body::load_procedural_model();
  double seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(speaker::Dataset::load(dir, model));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::filesystem::remove_all(dir);
  state.counters["s"] = seconds / double(state.iterations());
}

}  // namespace

void register_dataset_benchmarks() {
  benchmark::RegisterBenchmark("dataset/load 3 minutes", run_dataset_load)
      ->Unit(benchmark::kSecond)
      ->Iterations(3)
      ->UseRealTime();
  add_comparison({"dataset load + features, 3 min (s)", "dataset/load 3 minutes", "", "s"});
}

}  // namespace vkg::bench
