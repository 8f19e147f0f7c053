#include "tools/shaped_motion.h"

#include <CLI/CLI.hpp>
#include <cstdio>

namespace vkg::cli {

void add_shaped_motion_options(CLI::App& cmd, ShapedMotionOptions& o) {
  cmd.add_option("--model", o.model, "SMPL-X-layout body model .npz")->required();
  cmd.add_option("--motion", o.motion, "Motion .npz (poses, trans, betas, expressions)")
      ->required();
  cmd.add_option("--num-betas", o.num_betas,
                 "Shape coefficients to use (default: as many as model and motion both have)")
      ->check(CLI::Range(0, 300));
  cmd.add_option("--num-expressions", o.num_expressions,
                 "Expression coefficients to use (default: as many as both have)")
      ->check(CLI::Range(0, 100));
  cmd.add_option("--hands", o.hands,
                 "Hand rotations in the motion: absolute (AMASS, ours) or relative to the mean "
                 "hand (BEAT2); default: the file's hands_convention key, else absolute")
      ->check(CLI::IsMember({"absolute", "relative"}));
}

ShapedMotion read_shaped_motion(const ShapedMotionOptions& o) {
  body::MotionReadOptions read_options;
  if (!o.hands.empty()) read_options.hands = body::parse_hand_convention(o.hands, "--hands");
  const body::ShapeColumns columns = body::shape_columns(o.model);
  body::Motion motion = body::read_motion(o.motion, read_options);
  const body::CoefficientChoice coefficients =
      body::choose_coefficients(columns, motion, o.num_betas, o.num_expressions);
  body::Model model = body::load_model(o.model, {coefficients.betas, coefficients.expression});
  for (const auto& note : coefficients.notes) std::printf("note: %s\n", note.c_str());
  return {std::move(motion), std::move(model)};
}

}  // namespace vkg::cli
