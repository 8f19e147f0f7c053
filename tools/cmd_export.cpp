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

namespace vkg::cli {
namespace {

struct ExportOptions {
  std::string model, motion, out, axes = "auto", hands;
  int num_betas = -1;  // -1: as many as both the model file and the motion have
  int num_expressions = -1;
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
  io::Outputs outputs({o.model, o.motion});
  io::AtomicFile& file = outputs.add(o.out, "--out");

  body::MotionReadOptions read_options;
  if (!o.hands.empty()) read_options.hands = body::parse_hand_convention(o.hands, "--hands");
  const body::ShapeColumns columns = body::shape_columns(o.model);
  const body::Motion motion = body::read_motion(o.motion, read_options);
  const interchange::Axes axes =
      o.axes == "auto" ? axes_of(motion, o.motion) : interchange::parse_axes(o.axes, "--axes");
  const body::CoefficientChoice coefficients =
      body::choose_coefficients(columns, motion, o.num_betas, o.num_expressions);
  const body::Model model =
      body::load_model(o.model, {coefficients.betas, coefficients.expression});
  for (const auto& note : coefficients.notes) std::printf("note: %s\n", note.c_str());

  const auto start = std::chrono::steady_clock::now();
  const interchange::ExportSummary summary =
      interchange::write_export(file, format, model, motion, {axes, o.motion});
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
  cmd->add_option("--model", o->model, "SMPL-X-layout body model .npz")->required();
  cmd->add_option("--motion", o->motion, "Motion .npz (poses, trans, betas, expressions)")
      ->required();
  cmd->add_option("--out", o->out, "anim.glb, anim.gltf (buffer embedded) or anim.bvh")->required();
  cmd->add_option("--axes", o->axes,
                  "The motion's axes: camera (fit/generate: x right, y down, z forward; turned "
                  "y-up), y-up (SMPL-X's canonical axes, BEAT2: kept) or auto (from the body's "
                  "orientation)")
      ->check(CLI::IsMember({"auto", "camera", "y-up"}))
      ->capture_default_str();
  cmd->add_option("--num-betas", o->num_betas,
                  "Shape coefficients to use (default: as many as model and motion both have)")
      ->check(CLI::Range(0, 300));
  cmd->add_option("--num-expressions", o->num_expressions,
                  "Expression coefficients (morph targets) to use (default: as many as both "
                  "have)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--hands", o->hands,
                  "Hand rotations in the motion: absolute (AMASS, ours) or relative to the mean "
                  "hand (BEAT2); default: the file's hands_convention key, else absolute")
      ->check(CLI::IsMember({"absolute", "relative"}));
  cmd->callback([o] { run_export(*o); });
}

}  // namespace vkg::cli
