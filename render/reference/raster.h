#pragma once
// The CPU reference of the rasterizer (tests and conformance): pixel centres (OpenCV: u = i, v = j)
// inside a projected triangle are covered; the nearest triangle wins (depth from 1/z
// interpolated in screen space, as perspective-correct rasterizers do).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "render/camera.h"

namespace vkg::render::reference {

struct CpuRaster {
  uint32_t width = 0, height = 0;
  std::vector<int32_t> triangle;  // per pixel, -1 where uncovered
  std::vector<double> depth;      // camera z of the nearest triangle

  int64_t area() const;
  // Inclusive bounding box of covered pixels: {min_x, min_y, max_x, max_y}; all -1 if none.
  std::array<int, 4> bounds() const;
};

CpuRaster rasterize(const Camera& camera, std::span<const double> vertices,
                    std::span<const uint32_t> faces);

}  // namespace vkg::render::reference
