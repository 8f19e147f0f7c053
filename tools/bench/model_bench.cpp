// The audio2gestures network as docs/design.md lays it out (width 256): training windows/s at
// batch 16 for the reconstruction step (Adam) and the full DR² step (both branches, the
// discriminator and both optimizers), ms per 128-frame inference window at batch 1, and the
// seconds to generate 60 s of speech (1800 frames, 15 windows). vkgesture-baselines sets the
// same network in PyTorch on the CPU beside the training and inference rows
// (python/pytorch_baseline.py; python3-torch is no dependency of vkgesture).
#include <vector>

#include "conformance/conformance.h"
#include "gesture/dr2_step.h"
#include "gesture/generate.h"
#include "gesture/reconstruction_step.h"
#include "runtime/profile.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

constexpr uint32_t kBatch = 16;

std::vector<float> values(size_t n, uint32_t seed) {
  return conformance::random_floats(n, seed, -1.0f, 1.0f);
}

void reconstruction(benchmark::State& state) {
  nn::ParameterStore store;
  gesture::Audio2Gestures net(store);
  store.allocate(device(), 1);
  gesture::ReconstructionStep step(device(), net, store, kBatch, {});
  auto f = values(kBatch * 128 * 29, 2), p = values(kBatch * 59, 3),
       t = values(kBatch * 69 * 128, 4);
  step.run(f, p, t);  // compiles the pipelines
  Profile::global().clear();
  for (auto _ : state) step.run(f, p, t);
  state.counters["windows/s"] = rate(kBatch);
  state.counters["GFLOP/s"] = rate(kBatch * 3 * kModelForwardGflop);
}

void dr2(benchmark::State& state) {
  nn::ParameterStore g_store, d_store;
  gesture::Audio2Gestures net(g_store);
  gesture::PatchDiscriminator disc(d_store, 69);
  g_store.allocate(device(), 1);
  d_store.allocate(device(), 2);
  gesture::Dr2Step step(device(), net, g_store, &disc, &d_store, kBatch, {});
  auto f = values(kBatch * 128 * 29, 2), px = values(kBatch * 59, 3), py = values(kBatch * 59, 5);
  auto t = values(kBatch * 69 * 128, 4), r = values(kBatch * 69 * 128, 6);
  gesture::Dr2Batch batch{f, px, t, py, r};
  step.run(batch);  // compiles the pipelines
  Profile::global().clear();
  for (auto _ : state) step.run(batch);
  state.counters["windows/s"] = rate(kBatch);
}

// `batch_statistics`: the audio path's BatchNorms on the window's own statistics (what
// generation does), else on the running ones (PyTorch's eval mode, the baseline's).
void inference_window(benchmark::State& state, bool batch_statistics) {
  nn::ParameterStore store;
  gesture::Audio2Gestures net(store);
  store.allocate(device(), 1);
  gesture::GenerateOptions options;
  options.batch_statistics = batch_statistics;
  gesture::Generator gen(device(), net, store, options);
  auto f = values(128 * 29, 2), p = values(59, 3);
  gen.run(f, 128, p);  // compiles the pipelines
  Profile::global().clear();
  for (auto _ : state) gen.run(f, 128, p);
  state.counters["windows/s"] = rate(1);
}

void generate_minute(benchmark::State& state) {
  nn::ParameterStore store;
  gesture::Audio2Gestures net(store);
  store.allocate(device(), 1);
  gesture::Generator gen(device(), net, store);
  const uint32_t frames = 1800;
  auto f = values(size_t(frames) * 29, 2), p = values(59, 3);
  gen.run(f, frames, p);
  for (auto _ : state) gen.run(f, frames, p);
  state.counters["minutes/s"] = rate(1);
}

}  // namespace

void register_model_benchmarks() {
  benchmark::RegisterBenchmark(kModelTraining, reconstruction)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("model/dr2_step/batch 16", dr2)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(kModelInference, inference_window, false)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(kModelInferenceSpeechStatistics, inference_window, true)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("model/generate/60 s of speech", generate_minute)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  add_comparison({"training, reconstruction step (batch 16)", kModelTraining, "", "windows/s"});
  add_comparison({"training step GFLOP/s (3 x 0.68/window)", kModelTraining, "", "GFLOP/s"});
  add_comparison(
      {"training, full DR² step (batch 16)", "model/dr2_step/batch 16", "", "windows/s"});
  add_comparison({"inference window, running statistics", kModelInference, "", "windows/s"});
  add_comparison({"inference window, the window's statistics", kModelInferenceSpeechStatistics, "",
                  "windows/s"});
  add_comparison(
      {"generation of 60 s of speech", "model/generate/60 s of speech", "", "minutes/s"});
}

}  // namespace vkg::bench
