#pragma once
// A small line chart as a picture (the demo's loss.png): a few series against one x axis,
// a legend, axis ticks; drawn with OpenCV's built-in font, no plotting library needed.
#include <array>
#include <string>
#include <vector>

#include "render/pictures.h"

namespace vkg::pipeline {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::array<uint8_t, 3> rgb{30, 90, 200};
  bool dashed = false;  // a horizontal reference line (a baseline), drawn dashed
};

render::Picture line_plot(const std::vector<Series>& series, const std::string& title,
                          const std::string& x_label, uint32_t width = 800, uint32_t height = 480);

}  // namespace vkg::pipeline
