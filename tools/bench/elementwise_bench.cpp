// The elementwise passes of a training step at its sizes: LeakyReLU forward and backward over
// a decoder activation (batch 16, 256 channels, 128 frames) and one Adam step over the
// generator's parameter count, in millions of values per second. What they cost on a CPU
// driver is mostly per access and per workgroup, not arithmetic.
#include <deque>
#include <string>

#include "nn/ops/eltwise.h"
#include "nn/ops/optimizer.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

nn::Tensor filled(Device& dev, std::deque<Buffer>& keep, uint64_t n, uint32_t word) {
  keep.emplace_back(dev, n * 4);
  Recording fill(dev);
  fill.fill(keep.back(), word);
  fill.submit();
  return nn::Tensor(keep.back(), {uint32_t(n)});
}

void run_leaky_relu(benchmark::State& state, uint64_t n) {
  Device& dev = device();
  std::deque<Buffer> keep;
  const uint32_t small = 0x3c23d70a;  // 0.01f
  nn::Tensor x = filled(dev, keep, n, small), y = filled(dev, keep, n, 0),
             dy = filled(dev, keep, n, small), dx = filled(dev, keep, n, 0);
  Recording rec(dev);
  nn::record_leaky_relu(rec, x, y, 0.2f);
  nn::record_leaky_relu_backward(rec, x, dy, dx, 0.2f, false);
  rec.submit();  // first run compiles the pipelines
  for (auto _ : state) rec.submit();
  state.counters["Mvalues/s"] = rate(double(n) * 1e-6);
}

void run_adam(benchmark::State& state, uint64_t n) {
  Device& dev = device();
  std::deque<Buffer> keep;
  const uint32_t small = 0x3c23d70a;
  nn::Tensor p = filled(dev, keep, n, small), g = filled(dev, keep, n, small),
             m = filled(dev, keep, n, 0), v = filled(dev, keep, n, 0);
  nn::Adam adam(dev, nn::AdamOptions{});
  Recording rec(dev);
  adam.record(rec, p, g, m, v);
  adam.advance();
  rec.submit();
  for (auto _ : state) rec.submit();
  state.counters["Mvalues/s"] = rate(double(n) * 1e-6);
}

void add_row(const std::string& row, void (*run)(benchmark::State&, uint64_t), uint64_t n) {
  std::string name = "elementwise/" + row;
  benchmark::RegisterBenchmark(name.c_str(), run, n)->Unit(benchmark::kMillisecond)->UseRealTime();
  add_comparison({row, name, "", "Mvalues/s"});
}

}  // namespace

void register_elementwise_benchmarks() {
  add_row("leaky_relu fwd + bwd 16x256x128", run_leaky_relu, uint64_t(16) * 256 * 128);
  add_row("adam 5014981 parameters", run_adam, 5014981);
}

}  // namespace vkg::bench
