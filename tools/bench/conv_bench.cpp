// GFLOP/s of the heaviest convolution layers at batch 16, forward and both backward passes,
// each beside the plain GEMM kernel doing a GEMM of the same M, N, K (the im2col / col2im
// formulation of that pass), so the ratio shows what gathering the operands costs.
// FLOPs are 2 M N K of that GEMM for both rows.
#include <functional>
#include <string>

#include "nn/ops/conv.h"
#include "runtime/gemm.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

struct Sizes {
  uint32_t m, n, k;
  uint64_t flops() const { return 2ull * m * n * k; }
};

using Record = std::function<void(Recording&, Tensors&)>;

void run_layer(benchmark::State& state, const Record& record, Sizes sizes) {
  Device& dev = device();
  Tensors tensors(dev);
  Recording rec(dev);
  record(rec, tensors);
  rec.submit();  // first run compiles the pipelines
  for (auto _ : state) rec.submit();
  state.counters["GFLOP/s"] = rate(double(sizes.flops()) * 1e-9);
}

void run_gemm(benchmark::State& state, Sizes sizes) {
  Device& dev = device();
  Tensors tensors(dev);
  nn::Tensor a = tensors.make({sizes.m, sizes.k}), b = tensors.make({sizes.k, sizes.n});
  nn::Tensor c = tensors.make({sizes.m, sizes.n});
  Recording rec(dev);
  record_gemm(rec, {sizes.m, sizes.n, sizes.k}, *a.buffer, *b.buffer, *c.buffer);
  rec.submit();
  for (auto _ : state) rec.submit();
  state.counters["GFLOP/s"] = rate(double(sizes.flops()) * 1e-9);
}

void add_conv_row(const std::string& row, const Record& record, Sizes sizes) {
  std::string ours = "conv/vulkan/" + row;
  std::string base = "conv/gemm/" + row + " m" + std::to_string(sizes.m) + " n" +
                     std::to_string(sizes.n) + " k" + std::to_string(sizes.k);
  benchmark::RegisterBenchmark(ours.c_str(), run_layer, record, sizes)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(base.c_str(), run_gemm, sizes)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  add_comparison({row, ours, base, "GFLOP/s"});
}

}  // namespace

void register_conv_benchmarks() {
  const uint32_t n = 16;
  // audio.c3: Conv2d(128, 256, 4) on 32 x 5, time padded (1, 2) -> 32 x 2.
  const nn::Conv2dParams c3{1, 1, 1, 2, 0, 0};
  add_conv_row("audio.c3 conv2d fwd",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv2d(rec, t.make({n, 128, 32, 5}), t.make({256, 128, 4, 4}),
                                   t.make({256}), t.make({n, 256, 32, 2}), c3);
               },
               {256, n * 64, 128 * 16});
  add_conv_row("audio.c3 conv2d bwd data",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv2d_backward_data(rec, t.make({n, 256, 32, 2}),
                                                 t.make({256, 128, 4, 4}), t.make({n, 128, 32, 5}),
                                                 c3);
               },
               {128 * 16, n * 64, 256});
  add_conv_row("audio.c3 conv2d bwd weight",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv2d_backward_weight(rec, t.make({n, 128, 32, 5}),
                                                   t.make({n, 256, 32, 2}),
                                                   t.make({256, 128, 4, 4}), t.make({256}), c3);
               },
               {256, 128 * 16, n * 64});
  // audio.c1: Conv2d(1, 32, 4, stride 2) on 128 x 29, time padded (1, 1) -> 64 x 13. Its
  // weight gradient is a reduction of 13 312 terms into only 32 x 16 outputs.
  const nn::Conv2dParams c1{2, 2, 1, 1, 0, 0};
  add_conv_row("audio.c1 conv2d bwd weight",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv2d_backward_weight(rec, t.make({n, 1, 128, 29}),
                                                   t.make({n, 32, 64, 13}), t.make({32, 1, 4, 4}),
                                                   nn::Tensor(), c1);
               },
               {32, 16, n * 64 * 13});
  // audio.unet.up.3: ConvTranspose1d(512, 256, 4, 2, 1), 64 -> 128.
  const nn::ConvTranspose1dParams up{2, 1};
  add_conv_row("unet.up convT1d fwd",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv_transpose1d(rec, t.make({n, 512, 64}), t.make({512, 256, 4}),
                                             t.make({256}), t.make({n, 256, 128}), up);
               },
               {256, n * 128, 512 * 2});
  add_conv_row("unet.up convT1d bwd data",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv_transpose1d_backward_data(
                     rec, t.make({n, 256, 128}), t.make({512, 256, 4}), t.make({n, 512, 64}), up);
               },
               {512, n * 64, 256 * 4});
  add_conv_row("unet.up convT1d bwd weight",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv_transpose1d_backward_weight(
                     rec, t.make({n, 512, 64}), t.make({n, 256, 128}), t.make({512, 256, 4}),
                     t.make({256}), up);
               },
               {512, 256 * 4, n * 64});
  // face/body/hand.c1: Conv1d(288, 256, 3, 1, 1) over T = 128.
  const nn::Conv1dParams dec{1, 1, 1};
  add_conv_row("decoder conv1d fwd",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv1d(rec, t.make({n, 288, 128}), t.make({256, 288, 3}), t.make({256}),
                                   t.make({n, 256, 128}), dec);
               },
               {256, n * 128, 288 * 3});
  add_conv_row("decoder conv1d bwd data",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv1d_backward_data(rec, t.make({n, 256, 128}), t.make({256, 288, 3}),
                                                 t.make({n, 288, 128}), dec);
               },
               {288, n * 128, 256 * 3});
  add_conv_row("decoder conv1d bwd weight",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv1d_backward_weight(rec, t.make({n, 288, 128}),
                                                   t.make({n, 256, 128}), t.make({256, 288, 3}),
                                                   t.make({256}), dec);
               },
               {256, 288 * 3, n * 128});
  // Its bias gradient alone: 256 sums of N x T = 2048 terms (the GEMM of dy with a ones column).
  add_conv_row("decoder conv1d bwd bias",
               [=](Recording& rec, Tensors& t) {
                 nn::record_bias_backward(rec, t.make({n, 256, 128}), t.make({256}));
               },
               {256, 1, n * 128});
  // Batch 1 (one inference window): few outputs per layer, so the tile plan decides.
  add_conv_row("decoder conv1d fwd batch 1",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv1d(rec, t.make({1, 288, 128}), t.make({256, 288, 3}), t.make({256}),
                                   t.make({1, 256, 128}), dec);
               },
               {256, 128, 288 * 3});
  add_conv_row("unet.up convT1d fwd batch 1",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv_transpose1d(rec, t.make({1, 512, 64}), t.make({512, 256, 4}),
                                             t.make({256}), t.make({1, 256, 128}), up);
               },
               {256, 128, 512 * 2});
  add_conv_row("audio.c3 conv2d fwd batch 1",
               [=](Recording& rec, Tensors& t) {
                 nn::record_conv2d(rec, t.make({1, 128, 32, 5}), t.make({256, 128, 4, 4}),
                                   t.make({256}), t.make({1, 256, 32, 2}), c3);
               },
               {256, 64, 128 * 16});
}

}  // namespace vkg::bench
