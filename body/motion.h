#pragma once
// Motion files in the AMASS/BEAT2 convention (DESIGN.md "Files"): poses [T,165],
// trans [T,3], betas [N>=10], expressions [T,E>=10], mocap_frame_rate (optional scalar).
#include <filesystem>
#include <vector>

#include "body/model.h"
#include "body/params.h"

namespace vkg::body {

struct Motion {
  int frames = 0;
  double frame_rate = 30.0;
  std::vector<double> poses;        // frames x 165
  std::vector<double> translation;  // frames x 3
  std::vector<double> betas;        // shared by every frame
  std::vector<double> expressions;  // frames x expression_count()
  int expression_count() const { return frames ? int(expressions.size() / frames) : 0; }

  // Frame t's parameters for `model` (extra betas/expression coefficients are dropped).
  FrameParams<double> frame(const Model& model, int t) const;
};

// Validates keys, shapes, finite values and counts against the needs of the model
// (min_betas, min_expression); messages name the file and key.
Motion read_motion(const std::filesystem::path& path, int min_betas = 10, int min_expression = 10);
void write_motion(const std::filesystem::path& path, const Motion& motion);

}  // namespace vkg::body
