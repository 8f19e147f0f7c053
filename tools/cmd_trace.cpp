// vkgesture trace: the paths of the head, elbows and wrists over a motion drawn over a
// keyframe render (the supplement's Figure 2 trace maps).
#include <cstdio>
#include <memory>
#include <string>

#include "body/model.h"
#include "body/motion.h"
#include "io/error.h"
#include "render/sheets.h"
#include "runtime/device.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct TraceOptions {
  std::string model, motion, out, camera = "framing";
  render::TraceOptions trace;
};

void run_trace(TraceOptions o) {
  try {
    o.trace.camera = render::parse_camera(o.camera);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  body::Model model = body::load_model(o.model);
  body::Motion motion = body::read_motion(o.motion, model.num_betas, model.num_expression);
  if (o.trace.keyframe >= motion.frames)
    throw InputError("--keyframe " + std::to_string(o.trace.keyframe) + " is past the motion's " +
                     std::to_string(motion.frames) + " frames");
  Device device;
  render::Picture picture = render::trace_map(device, model, motion, o.trace);
  render::write_png(o.out, picture);
  std::printf("trace map of %d frames (%ux%u) -> %s\n", motion.frames, picture.width,
              picture.height, o.out.c_str());
}

}  // namespace

void add_trace(CLI::App& app) {
  auto* cmd = app.add_subcommand("trace", "Head, elbow and wrist paths over a keyframe render");
  auto o = std::make_shared<TraceOptions>();
  cmd->add_option("--model", o->model, "SMPL-X-layout body model .npz")->required();
  cmd->add_option("--motion", o->motion, "Motion .npz")->required();
  cmd->add_option("--out", o->out, "trace.png")->required();
  cmd->add_option("--size", o->trace.size, "Pixels (square)")
      ->check(CLI::Range(64u, 4096u))
      ->capture_default_str();
  cmd->add_option("--keyframe", o->trace.keyframe,
                  "Frame rendered under the paths (default: middle)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--camera", o->camera, "fit | framing")->capture_default_str();
  cmd->callback([o] { run_trace(*o); });
}

}  // namespace vkg::cli
