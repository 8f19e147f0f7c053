#pragma once
// Throughput of posing frames, for `vkgesture bench`: the GPU path (GpuSkinning: host
// upload of the batch, submit and wait; results stay on the device) or the CPU reference
// (body::lbs, one frame at a time, one thread). Random frames; the first batch is a warm-up
// (pipeline compilation) and is not timed.
#include <cstdint>

#include "body/model.h"
#include "runtime/device.h"

namespace vkg::render {

double skinning_frames_per_second(Device& device, const body::Model& model, uint32_t batch,
                                  bool gpu, double min_seconds = 1.0);

}  // namespace vkg::render
