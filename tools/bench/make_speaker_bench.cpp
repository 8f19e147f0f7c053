// make-speaker's cost: seconds of wall time per minute of synthetic speaker, espeak-ng runs,
// prosody, gesture rules and file writing included (target: at most 10 s per minute).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "synthetic/synthetic.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

constexpr double kMinutes = 1;

void run_make_speaker(benchmark::State& state) {
  const auto out =
      std::filesystem::temp_directory_path() / ("vkg_bench_speaker_" + std::to_string(getpid()));
  synthetic::SpeakerOptions options;
  options.out = out;
  options.minutes = kMinutes;
  double seconds = 0;
  uint64_t seed = 0;
  for (auto _ : state) {
    options.seed = seed++;
    std::filesystem::remove_all(out);  // make-speaker refuses a folder holding a speaker
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(synthetic::make_speaker(options));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::filesystem::remove_all(out);
  state.counters["s/min"] = seconds / (double(state.iterations()) * kMinutes);
}

}  // namespace

void register_make_speaker_benchmarks() {
  benchmark::RegisterBenchmark("make_speaker/1 minute", run_make_speaker)
      ->Unit(benchmark::kSecond)
      ->Iterations(2)
      ->UseRealTime();
  add_comparison({"make-speaker s per minute (espeak-ng)", "make_speaker/1 minute", "", "s/min"});
}

}  // namespace vkg::bench
