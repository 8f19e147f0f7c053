// Video fitting speed on the scripted speaker (procedural model, 1080x1080, 2 px noise, 5 %
// dropouts, 2 % glitches): the first frame's staged fit, and each later frame, temporal
// (warm start, shape and orientation held) beside --no-temporal (every frame from scratch).
#include <memory>

#include "body/procedural.h"
#include "fitting/fitter.h"
#include "fitting/synthetic_keypoints.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

constexpr int kFrames = 300;

const body::Model& fit_model() {
  static const body::Model m = body::load_procedural_model();
  return m;
}

const std::vector<fitting::PersonKeypoints>& keypoints() {
  static const auto k = fitting::synthetic_keypoints(
      fit_model(), fitting::speaking_motion(fit_model(), kFrames, 21), fitting::Camera{},
      {.noise_px = 2.0, .dropout = 0.05, .glitch = 0.02, .seed = 21});
  return k;
}

void first_frame(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto fitter = std::make_unique<fitting::VideoFitter>(fit_model(), fitting::FitOptions{});
    state.ResumeTiming();
    benchmark::DoNotOptimize(fitter->fit(keypoints()[0]));
  }
  state.counters["frames/s"] = rate(1);
}

void later_frames(benchmark::State& state, bool temporal) {
  const fitting::FitOptions options{.temporal = temporal};
  auto fitter = std::make_unique<fitting::VideoFitter>(fit_model(), options);
  fitter->fit(keypoints()[0]);
  int next = 1;
  for (auto _ : state) {
    if (next == kFrames) {
      state.PauseTiming();
      fitter = std::make_unique<fitting::VideoFitter>(fit_model(), options);
      fitter->fit(keypoints()[0]);
      next = 1;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(fitter->fit(keypoints()[next++]));
  }
  state.counters["frames/s"] = rate(1);
}

}  // namespace

void register_fit_benchmarks() {
  benchmark::RegisterBenchmark("fit/first_frame", first_frame)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("fit/later_frame/temporal", later_frames, true)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("fit/later_frame/no_temporal", later_frames, false)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  add_comparison({"fit first frame (staged SMPLify-X)", "fit/first_frame", "", "frames/s"});
  add_comparison({"fit later frame: temporal vs --no-temporal", "fit/later_frame/temporal",
                  "fit/later_frame/no_temporal", "frames/s"});
}

}  // namespace vkg::bench
