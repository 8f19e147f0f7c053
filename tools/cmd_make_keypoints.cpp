// vkgesture make-keypoints: synthetic OpenPose JSON from a motion (or the scripted speaking
// motion), projected through the fitting camera, with noise, dropouts and glitches.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "body/model.h"
#include "body/motion.h"
#include "fitting/synthetic_keypoints.h"
#include "io/atomic_folder.h"
#include "io/error.h"
#include "io/outputs.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct MakeKeypointsOptions {
  std::string model, motion, out, save_motion, stem = "frame";
  int scripted = 0;
  fitting::Camera camera;
  fitting::KeypointNoise noise{.noise_px = 2.0, .dropout = 0.05, .glitch = 0.02};
};

void run_make_keypoints(const MakeKeypointsOptions& o) {
  if (o.motion.empty() == (o.scripted == 0))
    throw InputError("make-keypoints: give exactly one of --motion and --scripted");
  const body::Model model = body::load_model(o.model);
  const body::Motion motion =
      o.scripted ? fitting::speaking_motion(model, o.scripted, o.noise.seed)
                 : body::read_motion(o.motion, model.num_betas, model.num_expression);
  const auto frames = fitting::synthetic_keypoints(model, motion, o.camera, o.noise);
  // The folder and --save-motion appear together, complete, or not at all: fit would take a
  // partial folder for a shorter video.
  io::AtomicFolder folder(o.out);
  io::Outputs outputs({o.model, o.motion});
  io::AtomicFile* saved =
      o.save_motion.empty() ? nullptr : &outputs.add(o.save_motion, "--save-motion");
  for (size_t t = 0; t < frames.size(); ++t)
    fitting::write_keypoint_file(
        fitting::keypoint_file_name(folder.temp_path().string(), o.stem, (long long)t),
        {frames[t]});
  if (saved) body::write_motion(saved->temp_path(), motion);
  folder.commit();
  outputs.commit();
  std::printf(
      "wrote %zu keypoint files (%.0fx%.0f, focal %.0f px, noise %.1f px, dropout %.3f, "
      "glitch %.3f, seed %u) -> %s\n",
      frames.size(), o.camera.width, o.camera.height, o.camera.focal, o.noise.noise_px,
      o.noise.dropout, o.noise.glitch, o.noise.seed, o.out.c_str());
}

}  // namespace

void add_make_keypoints(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "make-keypoints", "Synthetic OpenPose keypoints of a motion (noise, dropouts, glitches)");
  auto o = std::make_shared<MakeKeypointsOptions>();
  cmd->add_option("--model", o->model, "SMPL-X-layout body model .npz")->required();
  cmd->add_option("--motion", o->motion, "Motion .npz to project");
  cmd->add_option("--scripted", o->scripted,
                  "Instead of --motion: this many frames of the scripted speaking motion")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--save-motion", o->save_motion, "Also write the projected motion here (.npz)");
  cmd->add_option("--out", o->out, "Folder for <stem>_<frame>_keypoints.json")->required();
  cmd->add_option("--stem", o->stem, "File name stem")->capture_default_str();
  cmd->add_option("--width", o->camera.width, "Image width, pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--height", o->camera.height, "Image height, pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--focal", o->camera.focal, "Focal length, pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--noise-px", o->noise.noise_px, "Gaussian pixel noise (standard deviation)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--dropout", o->noise.dropout, "Probability that a point is missing")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--glitch", o->noise.glitch, "Probability per frame of a limb detected far off")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--seed", o->noise.seed, "Random seed")->capture_default_str();
  cmd->callback([o] { run_make_keypoints(*o); });
}

}  // namespace vkg::cli
