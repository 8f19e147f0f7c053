// vkgesture bench: every registered benchmark, then the comparison table (ours vs the CPU
// baseline measured in the same run, and the ratio).
#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include "tools/bench/bench.h"
#include "tools/commands.h"

namespace vkg::bench {
namespace {

std::unique_ptr<Device>& device_slot() {
  static std::unique_ptr<Device> d;
  return d;
}

std::vector<Comparison>& comparison_list() {
  static std::vector<Comparison> list;
  return list;
}

std::map<std::string, std::string>& note_map() {
  static std::map<std::string, std::string> notes;
  return notes;
}

class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  CollectingReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Defaults : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred || run.run_type != Run::RT_Iteration) continue;
      for (const auto& [name, counter] : run.counters)
        rates[run.run_name.function_name][name] = counter.value;
    }
  }
  std::map<std::string, std::map<std::string, double>> rates;
};

}  // namespace

Device& device() {
  if (!device_slot()) device_slot() = std::make_unique<Device>();
  return *device_slot();
}

void add_comparison(Comparison comparison) {
  comparison_list().push_back(std::move(comparison));
}
const std::vector<Comparison>& comparisons() {
  return comparison_list();
}

void set_baseline_note(const std::string& baseline, std::string note) {
  note_map()[baseline] = std::move(note);
}
const std::string* baseline_note(const std::string& baseline) {
  auto it = note_map().find(baseline);
  return it == note_map().end() ? nullptr : &it->second;
}

}  // namespace vkg::bench

namespace vkg::cli {

void add_bench(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "Benchmarks: GPU kernels against CPU baselines");
  auto filter = std::make_shared<std::string>();
  auto min_time = std::make_shared<double>(0.5);
  cmd->add_option("--filter", *filter,
                  "Only benchmarks whose name matches this regular expression");
  cmd->add_option("--min-time", *min_time, "Seconds each benchmark runs at least")
      ->capture_default_str();
  cmd->callback([filter, min_time] {
    bench::register_gemm_benchmarks();
    bench::register_conv_benchmarks();
    bench::register_batchnorm_benchmarks();
    bench::register_skin_benchmarks();
    bench::register_model_benchmarks();
    bench::register_fit_benchmarks();
    bench::register_make_speaker_benchmarks();
    bench::register_dataset_benchmarks();
    bench::register_render_benchmarks();
    std::string filter_flag =
        "--benchmark_filter=" + (filter->empty() ? std::string(".") : *filter);
    std::string time_flag = "--benchmark_min_time=" + std::to_string(*min_time);
    std::vector<std::string> args = {"vkgesture-bench", filter_flag, time_flag};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    int argc = static_cast<int>(argv.size());
    benchmark::Initialize(&argc, argv.data());
    std::printf("device: %s\n", bench::device().info().name.c_str());
    bench::CollectingReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);

    std::printf("\n%-42s %20s %20s %8s\n", "row", "vkgesture", "baseline", "ratio");
    std::set<std::string> noted;
    for (const bench::Comparison& c : bench::comparisons()) {
      auto ours = reporter.rates.find(c.ours);
      if (ours == reporter.rates.end()) continue;
      if (bench::baseline_note(c.baseline)) noted.insert(c.baseline);
      double value = ours->second[c.counter];
      auto base = reporter.rates.find(c.baseline);
      if (base == reporter.rates.end()) {
        std::printf("%-42s %10.1f %-9s %20s %8s\n", c.row.c_str(), value, c.counter.c_str(), "-",
                    "-");
        continue;
      }
      double baseline = base->second[c.counter];
      std::printf("%-42s %10.1f %-9s %10.1f %-9s %7.2fx\n", c.row.c_str(), value, c.counter.c_str(),
                  baseline, c.counter.c_str(), baseline > 0 ? value / baseline : 0.0);
    }
    for (const std::string& baseline : noted)
      std::printf("baseline %s: %s\n", baseline.c_str(), bench::baseline_note(baseline)->c_str());
    benchmark::Shutdown();
  });
}

}  // namespace vkg::cli
