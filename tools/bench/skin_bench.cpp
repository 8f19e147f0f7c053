// Skinned frames per second (10475 vertices, full pose correctives, normals and the 127
// joints) on the device beside the CPU reference (body::lbs, one thread), batch 1 and 128.
#include <string>

#include "body/lbs.h"
#include "body/procedural.h"
#include "body/random_pose.h"
#include "render/skinning.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

const body::Model& skin_model() {
  static const body::Model m = body::load_procedural_model();
  return m;
}

void run_skin_device(benchmark::State& state, uint32_t batch) {
  auto frames = body::random_frames(skin_model(), int(batch), 1234);
  render::GpuSkinning skinning(device(), skin_model(), batch);
  skinning.skin(frames);  // the first batch compiles the pipelines
  for (auto _ : state) skinning.skin(frames);
  state.counters["frames/s"] = rate(batch);
}

void run_reference(benchmark::State& state, uint32_t batch) {
  auto frames = body::random_frames(skin_model(), int(batch), 1234);
  for (auto _ : state)
    for (const auto& frame : frames) benchmark::DoNotOptimize(body::lbs(skin_model(), frame));
  state.counters["frames/s"] = rate(batch);
}

}  // namespace

void register_skin_benchmarks() {
  for (uint32_t batch : {1u, 128u}) {
    std::string suffix = "batch " + std::to_string(batch);
    std::string ours = "skin/vulkan/" + suffix, base = "skin/cpu_reference/" + suffix;
    benchmark::RegisterBenchmark(ours.c_str(), run_skin_device, batch)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(base.c_str(), run_reference, batch)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    add_comparison({"skinning " + suffix, ours, base, "frames/s"});
  }
}

}  // namespace vkg::bench
