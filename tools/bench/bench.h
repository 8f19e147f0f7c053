#pragma once
// `vkgesture bench`: Google Benchmark runs, then a table that sets each GPU row beside its
// baseline from the same run (a portable one: the CPU reference, a plain GEMM, real time).
// Each suite registers its benchmarks and comparisons; vkgesture-baselines (tools/baselines/)
// runs the same rows and sets Eigen and PyTorch beside some of them.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "nn/tensor.h"
#include "runtime/buffer.h"
#include "runtime/device.h"
#include "runtime/recorder.h"

namespace CLI {
class App;
}

namespace vkg::bench {

// One table row: the counter `counter` of benchmark `ours` against the same counter of
// benchmark `baseline`, or against a fixed figure (real time: 30 frames/s).
struct Comparison {
  std::string row;
  std::string ours;
  std::string baseline;        // empty: no baseline benchmark for this row
  std::string counter;         // "GFLOP/s", "frames/s", ...
  double fixed_baseline = 0;   // used when `baseline` is empty and this is positive
  std::string baseline_label;  // what the baseline is ("Eigen", "real time"); default: its name
};

Device& device();
void add_comparison(Comparison comparison);
const std::vector<Comparison>& comparisons();
// What a baseline ran on, or why it measured nothing this run (an optional dependency is
// missing); the table prints it below the rows that compare with `baseline`.
void set_baseline_note(const std::string& baseline, std::string note);
const std::string* baseline_note(const std::string& baseline);
// Sets benchmark `baseline` beside every comparison of `ours` on `counter` (throws when there
// is none): how vkgesture-baselines adds its CPU rows to the GPU rows' comparisons.
void set_baseline(const std::string& ours, const std::string& counter, const std::string& baseline);

// Device tensors for a benchmark, one buffer each, filled with one 32-bit pattern (0.01f by
// default: finite values keep the timing honest); they live as long as this object.
struct Tensors {
  static constexpr uint32_t kHundredth = 0x3c23d70a;  // 0.01f
  explicit Tensors(Device& dev) : device(dev) {}
  nn::Tensor make(std::vector<uint32_t> shape, uint32_t word = kHundredth) {
    uint64_t n = 1;
    for (uint32_t d : shape) n *= d;
    buffers.emplace_back(device, n * 4);
    Recording fill(device);
    fill.fill(buffers.back(), word);
    fill.submit();
    return nn::Tensor(buffers.back(), std::move(shape));
  }
  Device& device;
  std::deque<Buffer> buffers;
};

// Rate counter helper: value per second of measured time.
inline benchmark::Counter rate(double per_iteration) {
  return benchmark::Counter(per_iteration, benchmark::Counter::kIsIterationInvariantRate);
}

// The GEMM shapes of the gemm/vulkan/<name> rows, which the Eigen baseline runs too.
struct GemmRow {
  const char* name;
  uint32_t m, n, k;
  bool trans_a, trans_b;
};
std::span<const GemmRow> gemm_rows();

// The model rows the PyTorch baseline compares with, and the forward's FLOPs per window
// (docs/design.md); a training step is about 3 forwards (forward, backward-data, backward-weight).
constexpr const char* kModelTraining = "model/reconstruction_step/batch 16";
constexpr const char* kModelInference = "model/inference_window/batch 1";
constexpr const char* kModelInferenceSpeechStatistics =
    "model/inference_window/batch 1, speech statistics";
constexpr double kModelForwardGflop = 0.68;

void register_gemm_benchmarks();
void register_conv_benchmarks();
void register_batchnorm_benchmarks();
void register_elementwise_benchmarks();
void register_skin_benchmarks();
void register_model_benchmarks();
void register_fit_benchmarks();
void register_make_speaker_benchmarks();
void register_dataset_benchmarks();
void register_render_benchmarks();
void register_speak_benchmarks();
// Every register_*_benchmarks above: the rows of `vkgesture bench`.
void register_device_benchmarks();

// The bench's options (--filter, --min-time, --json, --quick) on `cmd`, whose callback calls
// `register_rows`, runs what the options choose and prints the table.
void add_bench_options(CLI::App& cmd, const std::function<void()>& register_rows);

}  // namespace vkg::bench
