// vkgesture export: a motion on the shaped body for other programs (Blender, game engines):
// glTF 2.0 (.glb, .gltf) or BVH (.bvh), by the extension (interchange/write_export.h).
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "body/beat2_motion.h"
#include "body/model.h"
#include "body/motion.h"
#include "interchange/write_export.h"
#include "io/error.h"
#include "io/outputs.h"
#include "tools/commands.h"
#include "tools/shaped_motion.h"

namespace vkg::cli {
namespace {

struct ExportOptions {
  ShapedMotionOptions input;
  std::string out, axes = "auto";
};

// --axes auto: the motion's own orientation says (body::world_axes): the camera's axes for
// fitted and generated motion, y-up for BEAT2 files and what a model trained on them makes.
interchange::Axes axes_of(const body::Motion& motion, const std::string& file) {
  switch (body::world_axes(motion)) {
    case body::WorldAxes::Camera:
      return interchange::Axes::Camera;
    case body::WorldAxes::YUp:
      return interchange::Axes::YUp;
    default:
      throw InputError(file +
                       ": poses: the body's up is neither the camera's -y nor +y (z-up "
                       "AMASS axes, or lying down); give --axes camera or --axes y-up");
  }
}

void run_export(const ExportOptions& o) {
  const interchange::Format format = interchange::format_for(o.out, "--out");
  io::Outputs outputs({o.input.model, o.input.motion});
  io::AtomicFile& file = outputs.add(o.out, "--out");
  const auto [motion, model] = read_shaped_motion(o.input);
  const interchange::Axes axes = o.axes == "auto" ? axes_of(motion, o.input.motion)
                                                  : interchange::parse_axes(o.axes, "--axes");

  const auto start = std::chrono::steady_clock::now();
  const interchange::ExportSummary summary =
      interchange::write_export(file, format, model, motion, {axes, o.input.motion});
  outputs.commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%s: %d frames at %g fps, 55 joints, %d expression weights per frame, %d joints moved "
      "by the expressions, %s axes, in %.2f s\n",
      o.out.c_str(), summary.frames, motion.frame_rate, summary.expressions, summary.moving_joints,
      interchange::axes_name(axes), seconds);
}

}  // namespace

void add_export(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "export", "A motion on the shaped body as glTF 2.0 (.glb, .gltf) or BVH (.bvh)");
  auto o = std::make_shared<ExportOptions>();
  add_shaped_motion_options(*cmd, o->input);
  cmd->add_option("--out", o->out, "anim.glb, anim.gltf (buffer embedded) or anim.bvh")->required();
  cmd->add_option("--axes", o->axes,
                  "The motion's axes: camera (fit/generate: x right, y down, z forward; turned "
                  "y-up), y-up (SMPL-X's canonical axes, BEAT2: kept) or auto (from the body's "
                  "orientation)")
      ->check(CLI::IsMember({"auto", "camera", "y-up"}))
      ->capture_default_str();
  cmd->callback([o] { run_export(*o); });
}

}  // namespace vkg::cli
