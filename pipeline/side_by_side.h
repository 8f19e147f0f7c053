#pragma once
// Two motions of the same speech seen by one camera, side by side in one MP4 with the
// speech: the demo's generated motion beside the ground truth of held-out audio.
#include <filesystem>
#include <string>

#include "body/model.h"
#include "body/motion.h"
#include "runtime/device.h"

namespace vkg::pipeline {

struct SideBySideOptions {
  uint32_t half = 540;  // each side is half x half pixels (even)
  uint32_t msaa = 4;
  std::string left_label = "generated", right_label = "ground truth";
};

// The right motion is rendered first into a temporary MP4 beside `out` and decoded again
// while the left one renders, so only a few frames are ever held in memory. Both use the
// fitting camera (their translations are in camera coordinates).
void render_side_by_side(Device& device, const body::Model& body, const body::Motion& left,
                         const body::Motion& right, const std::filesystem::path& speech,
                         const std::filesystem::path& out, const SideBySideOptions& options);

}  // namespace vkg::pipeline
