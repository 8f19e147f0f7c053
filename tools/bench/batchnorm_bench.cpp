// BatchNorm training layers at batch 16: the forward (batch statistics, running statistics,
// normalised output) and the backward (dx, dgamma, dbeta) in one recording, as a training
// step runs them, in millions of input values per second. Shapes of the network's layers,
// and one with a single channel, whose statistics split across workgroups.
#include <string>
#include <vector>

#include "nn/ops/batchnorm.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

void run_batchnorm(benchmark::State& state, std::vector<uint32_t> shape) {
  Device& dev = device();
  uint32_t c = shape[1];
  uint64_t n = 1;
  for (uint32_t d : shape) n *= d;
  Tensors t(dev);
  const uint32_t one = 0x3f800000;  // 1.0f
  nn::Tensor x = t.make(shape), y = t.make(shape, 0), dy = t.make(shape), dx = t.make(shape, 0);
  nn::BatchNormTensors bn{t.make({c}, one), t.make({c}, 0), t.make({c}, 0), t.make({c}, one)};
  nn::Tensor saved = t.make({2 * c}, 0), dgamma = t.make({c}, 0), dbeta = t.make({c}, 0);
  Recording rec(dev);
  nn::record_batchnorm_train(rec, x, y, bn, saved);
  nn::record_batchnorm_backward(rec, x, dy, bn.gamma, saved, dx, dgamma, dbeta);
  rec.submit();  // first run compiles the pipelines
  for (auto _ : state) rec.submit();
  state.counters["Mvalues/s"] = rate(double(n) * 1e-6);
}

void add_batchnorm_row(const std::string& row, const std::vector<uint32_t>& shape) {
  std::string name = "batchnorm/" + row;
  benchmark::RegisterBenchmark(name.c_str(), run_batchnorm, shape)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  add_comparison({row + " (train fwd + bwd)", name, "", "Mvalues/s"});
}

}  // namespace

void register_batchnorm_benchmarks() {
  add_batchnorm_row("audio.c1 bn2d 16x32x64x13", {16, 32, 64, 13});
  add_batchnorm_row("unet.down.0 bn1d 16x256x32", {16, 256, 32});
  add_batchnorm_row("unet.up.3 bn1d 16x256x128", {16, 256, 128});
  add_batchnorm_row("one channel bn1d 16x1x8192", {16, 1, 8192});
  add_batchnorm_row("two channels bn1d 16x2x4096", {16, 2, 4096});
}

}  // namespace vkg::bench
