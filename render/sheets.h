#pragma once
// Pictures that summarise a motion. A contact sheet: a grid of evenly spaced frames, each
// with its timestamp. A trace map (the supplement's Figure 2): the paths of the head, the
// elbows and the wrists over the whole clip, drawn over a render of one keyframe, all seen
// by one camera, which shows a speaker's range of motion at a glance.
#include <array>
#include <cstdint>

#include "body/model.h"
#include "body/motion.h"
#include "render/pictures.h"
#include "render/render_motion.h"
#include "runtime/device.h"

namespace vkg::render {

struct SheetOptions {
  uint32_t cell = 256;  // each frame is cell x cell pixels
  uint32_t columns = 4;
  uint32_t count = 12;  // frames shown (at most the motion's)
  CameraKind camera = CameraKind::Framing;
  std::array<float, 3> colour{0.70f, 0.72f, 0.78f};
};

// The frame indices a sheet of `count` shows: first and last included, evenly spaced.
std::vector<int> sheet_frames(int motion_frames, uint32_t count);
Picture contact_sheet(Device& device, const body::Model& model, const body::Motion& motion,
                      const SheetOptions& options);

struct TracedJoint {
  int joint;  // SMPL-X joint index
  const char* name;
  std::array<uint8_t, 3> rgb;
};
// Drawn in this order (later paths over earlier ones).
inline constexpr std::array<TracedJoint, 5> kTracedJoints = {{{15, "head", {230, 160, 20}},
                                                              {18, "left elbow", {40, 110, 230}},
                                                              {19, "right elbow", {200, 40, 160}},
                                                              {20, "left wrist", {20, 170, 60}},
                                                              {21, "right wrist", {220, 40, 30}}}};

struct TraceOptions {
  uint32_t size = 1080;
  int keyframe = -1;  // -1: the middle frame
  CameraKind camera = CameraKind::Framing;
  std::array<float, 3> colour{0.70f, 0.72f, 0.78f};
};

// The camera the trace map uses (for tests that project the joints themselves).
Camera trace_camera(Device& device, const body::Model& model, const body::Motion& motion,
                    const TraceOptions& options);
Picture trace_map(Device& device, const body::Model& model, const body::Motion& motion,
                  const TraceOptions& options);

}  // namespace vkg::render
