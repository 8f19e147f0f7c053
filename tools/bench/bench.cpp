// The bench runner of `vkgesture bench` and vkgesture-baselines: every registered benchmark,
// then the comparison table (ours vs the baseline measured in the same run, and the ratio).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/error.h"
#include "runtime/host_cpu.h"
#include "runtime/tile_profile.h"

#include "tools/bench/bench.h"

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
  // `to_stderr`: the benchmark lines go to stderr (stdout then carries only the JSON).
  explicit CollectingReporter(bool to_stderr)
      : ConsoleReporter(isatty(to_stderr ? STDERR_FILENO : STDOUT_FILENO) ? OO_Defaults
                                                                          : OO_Tabular) {
    SetOutputStream(to_stderr ? &std::cerr : &std::cout);
    SetErrorStream(&std::cerr);
  }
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

void set_baseline(const std::string& ours, const std::string& counter,
                  const std::string& baseline) {
  bool found = false;
  for (Comparison& c : comparison_list())
    if (c.ours == ours && c.counter == counter) {
      c.baseline = baseline;
      found = true;
    }
  // A renamed GPU row would otherwise drop its baseline from the table without a word.
  if (!found) throw std::logic_error("bench: no comparison of " + ours + " on " + counter);
}

void register_device_benchmarks() {
  register_gemm_benchmarks();
  register_conv_benchmarks();
  register_batchnorm_benchmarks();
  register_elementwise_benchmarks();
  register_skin_benchmarks();
  register_model_benchmarks();
  register_fit_benchmarks();
  register_make_speaker_benchmarks();
  register_dataset_benchmarks();
  register_render_benchmarks();
  register_speak_benchmarks();
}

namespace {

// One line of the table: a comparison, or a measured benchmark that has none.
struct TableRow {
  std::string row, unit, baseline_label;
  std::string note;  // what the baseline ran on, or why it measured nothing
  double value = 0, baseline = std::nan("");
  double ratio() const { return baseline > 0 ? value / baseline : std::nan(""); }
};

std::vector<TableRow> table_rows(const CollectingReporter& reporter) {
  std::vector<TableRow> rows;
  std::set<std::string> shown;
  for (const Comparison& c : comparisons()) {
    auto ours = reporter.rates.find(c.ours);
    if (ours == reporter.rates.end() || !ours->second.count(c.counter)) continue;
    TableRow r{c.row, c.counter, c.baseline_label, "", ours->second.at(c.counter)};
    if (const std::string* note = baseline_note(c.baseline)) r.note = *note;
    shown.insert(c.ours);
    if (!c.baseline.empty()) {
      shown.insert(c.baseline);
      auto base = reporter.rates.find(c.baseline);
      if (base != reporter.rates.end() && base->second.count(c.counter))
        r.baseline = base->second.at(c.counter);
      if (r.baseline_label.empty()) r.baseline_label = c.baseline;
    } else if (c.fixed_baseline > 0) {
      r.baseline = c.fixed_baseline;
    }
    rows.push_back(r);
  }
  // Benchmarks no comparison names still get their rows (every counter they report).
  for (const auto& [name, counters] : reporter.rates) {
    if (shown.count(name)) continue;
    for (const auto& [counter, value] : counters) rows.push_back({name, counter, "", "", value});
  }
  return rows;
}

// `machine`: the device and host lines, printed again right above the ratios they qualify.
void print_table(const std::string& machine, const std::vector<TableRow>& rows) {
  std::printf("\n%s", machine.c_str());
  std::printf("%-44s %12s %-10s %12s %-34s %8s\n", "row", "vkgesture", "unit", "baseline", "(what)",
              "ratio");
  for (const TableRow& r : rows) {
    char base[32] = "-", ratio[32] = "-";
    if (!std::isnan(r.baseline)) std::snprintf(base, sizeof base, "%.2f", r.baseline);
    if (!std::isnan(r.ratio())) std::snprintf(ratio, sizeof ratio, "%.2fx", r.ratio());
    std::printf("%-44s %12.2f %-10s %12s %-34s %8s\n", r.row.c_str(), r.value, r.unit.c_str(), base,
                r.baseline_label.c_str(), ratio);
  }
  std::set<std::string> noted;
  for (const TableRow& r : rows)
    if (!r.note.empty() && noted.insert(r.baseline_label).second)
      std::printf("baseline %s: %s\n", r.baseline_label.c_str(), r.note.c_str());
}

std::string json_rows(const std::string& device, const std::vector<TableRow>& rows) {
  nlohmann::json j;
  j["device"] = device;
  j["tile_profile"] = vkg::bench::device().info().tiles->name;
  j["host_cpu"] = {{"model", host_cpu().model},
                   {"vector_extensions", host_cpu().vector_extensions},
                   {"lavapipe_targets", isa_name(host_cpu().driver_isa)},
                   {"lavapipe_settings", lavapipe_settings()}};
  j["rows"] = nlohmann::json::array();
  for (const TableRow& r : rows) {
    auto number = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
    j["rows"].push_back({{"row", r.row},
                         {"value", r.value},
                         {"unit", r.unit},
                         {"baseline", number(r.baseline)},
                         {"baseline_label", r.baseline_label},
                         {"ratio", number(r.ratio())},
                         {"baseline_note", r.note}});
  }
  return j.dump(2);
}

// --quick leaves out the rows that take tens of seconds an iteration (whole videos, a minute
// of speech, training the full step, three minutes of speaker data).
constexpr const char* kSlowRows =
    "speak/|render/end_to_end|render/libx264|model/dr2|dataset/|make_speaker/";

}  // namespace

void add_bench_options(CLI::App& cmd, const std::function<void()>& register_rows) {
  auto filter = std::make_shared<std::string>();
  auto min_time = std::make_shared<double>(0.5);
  auto json = std::make_shared<bool>(false);
  auto quick = std::make_shared<bool>(false);
  cmd.add_option("--filter", *filter, "Only benchmarks whose name matches this regular expression");
  cmd.add_option("--min-time", *min_time, "Seconds each benchmark runs at least")
      ->capture_default_str();
  cmd.add_flag("--json", *json, "Print the table as JSON on stdout (benchmark output on stderr)");
  cmd.add_flag("--quick", *quick, "Under a minute: short runs, the slowest rows left out");
  cmd.callback([filter, min_time, json, quick, register_rows] {
    register_rows();
    std::string pattern = filter->empty() ? std::string(".") : *filter;
    if (*quick) pattern = "-" + std::string(kSlowRows);
    if (*quick && !filter->empty())
      throw InputError("bench: --quick chooses its own rows; give --filter or --quick, not both");
    std::vector<std::string> args = {
        "vkgesture-bench", "--benchmark_filter=" + pattern,
        "--benchmark_min_time=" + std::to_string(*quick ? 0.05 : *min_time)};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    int argc = static_cast<int>(argv.size());
    benchmark::Initialize(&argc, argv.data());
    // With --json the JSON alone goes to stdout; Google Benchmark's own lines to stderr.
    FILE* human = *json ? stderr : stdout;
    const std::string device_name = device().info().name;
    const std::string machine = "device: " + device_name + ", tile profile " +
                                device().info().tiles->name + "\nhost CPU: " + describe_host_cpu() +
                                "\n";
    std::fputs(machine.c_str(), human);
    CollectingReporter reporter(*json);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    const std::vector<TableRow> rows = table_rows(reporter);
    if (*json)
      std::printf("%s\n", json_rows(device_name, rows).c_str());
    else
      print_table(machine, rows);
    benchmark::Shutdown();
  });
}

}  // namespace vkg::bench
