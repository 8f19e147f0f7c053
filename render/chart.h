#pragma once
// Line charts as PNG (the training loss curve of `train` and the demo): series over a shared
// x axis, with axes, ticks, a legend and optional horizontal reference lines, drawn with
// OpenCV and written atomically.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vkg::render {

struct ChartSeries {
  std::string label;
  std::array<uint8_t, 3> rgb{0, 0, 0};
  std::vector<double> x, y;  // same length; non-finite points are skipped
  bool markers = false;      // a dot at each point (sparse series such as validation passes)
  int thickness = 2;
};

struct ChartLine {  // a dashed horizontal line across the plot, e.g. a baseline
  std::string label;
  std::array<uint8_t, 3> rgb{0, 0, 0};
  double y = 0;
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  std::vector<ChartLine> lines;
  uint32_t width = 960, height = 540;
};

// Throws std::invalid_argument when no series has a finite point.
void write_chart(const std::filesystem::path& path, const Chart& chart);

}  // namespace vkg::render
