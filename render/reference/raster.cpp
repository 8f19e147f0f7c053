#include "render/reference/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkg::render::reference {

int64_t CpuRaster::area() const {
  return std::count_if(triangle.begin(), triangle.end(), [](int32_t t) { return t >= 0; });
}

std::array<int, 4> CpuRaster::bounds() const {
  std::array<int, 4> b{int(width), int(height), -1, -1};
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x)
      if (triangle[size_t(y) * width + x] >= 0) {
        b[0] = std::min(b[0], int(x));
        b[1] = std::min(b[1], int(y));
        b[2] = std::max(b[2], int(x));
        b[3] = std::max(b[3], int(y));
      }
  if (b[2] < 0) b = {-1, -1, -1, -1};
  return b;
}

CpuRaster rasterize(const Camera& camera, std::span<const double> vertices,
                    std::span<const uint32_t> faces) {
  CpuRaster r;
  r.width = camera.width;
  r.height = camera.height;
  r.triangle.assign(size_t(r.width) * r.height, -1);
  r.depth.assign(r.triangle.size(), std::numeric_limits<double>::infinity());
  size_t V = vertices.size() / 3;
  std::vector<double> u(V), v(V), z(V);
  for (size_t i = 0; i < V; ++i) {
    Vec3 p{vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]};
    z[i] = camera.to_camera(p)[2];
    auto px = camera.project(p);
    u[i] = px[0];
    v[i] = px[1];
  }
  for (size_t f = 0; f < faces.size() / 3; ++f) {
    uint32_t a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
    if (z[a] < camera.near || z[b] < camera.near || z[c] < camera.near) continue;
    double area = (u[b] - u[a]) * (v[c] - v[a]) - (u[c] - u[a]) * (v[b] - v[a]);
    if (area == 0) continue;
    int x0 = std::max(0, int(std::ceil(std::min({u[a], u[b], u[c]}))));
    int x1 = std::min(int(r.width) - 1, int(std::floor(std::max({u[a], u[b], u[c]}))));
    int y0 = std::max(0, int(std::ceil(std::min({v[a], v[b], v[c]}))));
    int y1 = std::min(int(r.height) - 1, int(std::floor(std::max({v[a], v[b], v[c]}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        double wa = ((u[b] - x) * (v[c] - y) - (u[c] - x) * (v[b] - y)) / area;
        double wb = ((u[c] - x) * (v[a] - y) - (u[a] - x) * (v[c] - y)) / area;
        double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        double depth = 1 / (wa / z[a] + wb / z[b] + wc / z[c]);
        size_t at = size_t(y) * r.width + x;
        if (depth < r.depth[at]) {
          r.depth[at] = depth;
          r.triangle[at] = int32_t(f);
        }
      }
  }
  return r;
}

}  // namespace vkg::render::reference
