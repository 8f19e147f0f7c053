// The elementwise passes of a training step at its sizes: LeakyReLU forward and backward over
// a decoder activation (batch 16, 256 channels, 128 frames) and one Adam step over the
// generator's parameter count, in millions of values per second. What they cost on a CPU
// driver is mostly per access and per workgroup, not arithmetic.
#include <string>

#include "nn/ops/eltwise.h"
#include "nn/ops/optimizer.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

void run_leaky_relu(benchmark::State& state, uint32_t n) {
  Device& dev = device();
  Tensors t(dev);
  nn::Tensor x = t.make({n}), y = t.make({n}, 0), dy = t.make({n}), dx = t.make({n}, 0);
  Recording rec(dev);
  nn::record_leaky_relu(rec, x, y, 0.2f);
  nn::record_leaky_relu_backward(rec, x, dy, dx, 0.2f, false);
  rec.submit();  // first run compiles the pipelines
  for (auto _ : state) rec.submit();
  state.counters["Mvalues/s"] = rate(double(n) * 1e-6);
}

void run_adam(benchmark::State& state, uint32_t n) {
  Device& dev = device();
  Tensors t(dev);
  nn::Tensor p = t.make({n}), g = t.make({n}), m = t.make({n}, 0), v = t.make({n}, 0);
  nn::Adam adam(dev, nn::AdamOptions{});
  Recording rec(dev);
  adam.record(rec, p, g, m, v);
  adam.advance();
  rec.submit();
  for (auto _ : state) rec.submit();
  state.counters["Mvalues/s"] = rate(double(n) * 1e-6);
}

void add_elementwise_row(const std::string& row, void (*run)(benchmark::State&, uint32_t),
                         uint32_t n) {
  std::string name = "elementwise/" + row;
  benchmark::RegisterBenchmark(name.c_str(), run, n)->Unit(benchmark::kMillisecond)->UseRealTime();
  add_comparison({row, name, "", "Mvalues/s"});
}

}  // namespace

void register_elementwise_benchmarks() {
  add_elementwise_row("leaky_relu fwd + bwd 16x256x128", run_leaky_relu, 16 * 256 * 128);
  add_elementwise_row("adam 5014981 parameters", run_adam, 5014981);
}

}  // namespace vkg::bench
