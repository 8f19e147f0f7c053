#pragma once
// `vkgesture bench`: Google Benchmark runs, then a table that sets each GPU row beside its
// CPU baseline from the same run. Each suite registers its benchmarks and comparisons.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "nn/tensor.h"
#include "runtime/buffer.h"
#include "runtime/device.h"
#include "runtime/recorder.h"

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

}  // namespace vkg::bench
