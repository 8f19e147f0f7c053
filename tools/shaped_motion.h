#pragma once
// A motion and the body model shaped for it, as `skin` and `export` take them: --model,
// --motion, --num-betas, --num-expressions and --hands, read cheap checks first (the model's
// header, the motion, then the model's arrays with the coefficients both have).
#include <string>

#include "body/model.h"
#include "body/motion.h"

namespace CLI {
class App;
}

namespace vkg::cli {

struct ShapedMotionOptions {
  std::string model, motion;
  std::string hands;   // empty: the motion file's hands_convention, else absolute
  int num_betas = -1;  // -1: as many as both the model file and the motion have
  int num_expressions = -1;
};

void add_shaped_motion_options(CLI::App& cmd, ShapedMotionOptions& options);

struct ShapedMotion {
  body::Motion motion;
  body::Model model;
};

// Prints a note for each coefficient count it had to choose.
ShapedMotion read_shaped_motion(const ShapedMotionOptions& options);

}  // namespace vkg::cli
