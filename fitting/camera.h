#pragma once
// The camera SMPLify-X fits with: perspective, rotation identity, OpenCV axes (x right, y down,
// z forward), the principal point at the image centre and one focal length in pixels for both
// axes. The body's translation in camera coordinates is the only translation, so a posed point
// X (translation included) lands at (f X/Z + cx, f Y/Z + cy).
#include <array>

namespace vkg::fitting {

struct Camera {
  double focal = 5000.0;
  double width = 1080.0;
  double height = 1080.0;
  double cx() const { return width / 2; }
  double cy() const { return height / 2; }

  std::array<double, 2> project(const double* X) const {
    return {focal * X[0] / X[2] + cx(), focal * X[1] / X[2] + cy()};
  }
};

}  // namespace vkg::fitting
