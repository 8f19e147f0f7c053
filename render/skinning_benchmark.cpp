#include "render/skinning_benchmark.h"

#include <chrono>

#include "body/lbs.h"
#include "body/random_pose.h"
#include "render/skinning.h"

namespace vkg::render {

double skinning_frames_per_second(Device& device, const body::Model& model, uint32_t batch,
                                  bool gpu, double min_seconds) {
  using Clock = std::chrono::steady_clock;
  auto frames = body::random_frames(model, int(batch), 1234);
  std::unique_ptr<GpuSkinning> skinning;
  if (gpu) {
    skinning = std::make_unique<GpuSkinning>(device, model, batch);
    skinning->skin(frames);
  }
  size_t done = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  do {  // at least one timed batch
    if (gpu) {
      skinning->skin(frames);
    } else {
      for (const auto& f : frames) body::lbs(model, f);
    }
    done += batch;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < min_seconds);
  return double(done) / elapsed;
}

}  // namespace vkg::render
