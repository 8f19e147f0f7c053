#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vkg::render {
namespace {

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 normalized(const Vec3& a) {
  double n = std::sqrt(dot(a, a));
  if (!(n > 1e-12)) throw std::invalid_argument("framing camera: degenerate direction");
  return {a[0] / n, a[1] / n, a[2] / n};
}
// Rodrigues rotation of v about the unit axis k by angle a.
Vec3 rotate(const Vec3& v, const Vec3& k, double a) {
  Vec3 kxv = cross(k, v);
  double c = std::cos(a), s = std::sin(a), kv = dot(k, v) * (1 - c);
  return {v[0] * c + kxv[0] * s + k[0] * kv, v[1] * c + kxv[1] * s + k[1] * kv,
          v[2] * c + kxv[2] * s + k[2] * kv};
}

}  // namespace

Vec3 Camera::to_camera(const Vec3& p) const {
  const auto& r = rotation;
  return {r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + translation[0],
          r[3] * p[0] + r[4] * p[1] + r[5] * p[2] + translation[1],
          r[6] * p[0] + r[7] * p[1] + r[8] * p[2] + translation[2]};
}

std::array<double, 2> Camera::project(const Vec3& p) const {
  Vec3 q = to_camera(p);
  return {fx * q[0] / q[2] + cx, fy * q[1] / q[2] + cy};
}

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  uint32_t x = std::min(a.x, b.x), y = std::min(a.y, b.y);
  uint32_t right = std::max(a.x + a.width, b.x + b.width);
  uint32_t bottom = std::max(a.y + a.height, b.y + b.height);
  return {x, y, right - x, bottom - y};
}

PixelRect covered_pixels(const Camera& camera, std::span<const float> points, size_t stride) {
  if (stride < 3) throw std::invalid_argument("covered_pixels: a stride under 3 floats");
  const PixelRect whole{0, 0, camera.width, camera.height};
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (size_t i = 0; i + 3 <= points.size(); i += stride) {
    Vec3 q = camera.to_camera({points[i], points[i + 1], points[i + 2]});
    if (!(q[2] > 1e-6)) return whole;
    double uv[2] = {camera.fx * q[0] / q[2] + camera.cx, camera.fy * q[1] / q[2] + camera.cy};
    for (int k = 0; k < 2; ++k) {
      if (!std::isfinite(uv[k])) return whole;
      lo[k] = std::min(lo[k], uv[k]);
      hi[k] = std::max(hi[k], uv[k]);
    }
  }
  // Pixel i spans u in [i - 0.5, i + 0.5] (its centre at u = i).
  const double size[2] = {double(camera.width), double(camera.height)};
  uint32_t first[2], end[2];
  for (int k = 0; k < 2; ++k) {
    double a = std::floor(lo[k] + 0.5) - 2, b = std::floor(hi[k] + 0.5) + 3;
    if (!(a < size[k]) || !(b > 0)) return {};  // nothing in the image (or no points)
    first[k] = uint32_t(std::max(a, 0.0));
    end[k] = uint32_t(std::min(b, size[k]));
  }
  return {first[0], first[1], end[0] - first[0], end[1] - first[1]};
}

Camera fitting_camera(uint32_t width, uint32_t height) {
  Camera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 5000.0 * height / 1080.0;
  c.cx = width / 2.0;
  c.cy = height / 2.0;
  return c;
}

Camera framing_camera(const MotionExtent& extent, uint32_t width, uint32_t height, double azimuth) {
  if (extent.points.size() < 3) throw std::invalid_argument("framing camera: no points");
  Camera c = fitting_camera(width, height);
  Vec3 up = normalized(extent.up);
  // Forward made perpendicular to up, then turned about it.
  Vec3 forward = extent.forward;
  double along = dot(forward, up);
  forward = normalized(
      {forward[0] - along * up[0], forward[1] - along * up[1], forward[2] - along * up[2]});
  forward = rotate(forward, up, azimuth);
  // Camera axes in world coordinates: z looks at the body's front, y is down, x = y cross z.
  Vec3 z = {-forward[0], -forward[1], -forward[2]};
  Vec3 y = {-up[0], -up[1], -up[2]};
  Vec3 x = cross(y, z);
  c.rotation = {x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]};

  // The box of the points in the camera's axes, then the distance at which it fits.
  const double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (size_t i = 0; i + 2 < extent.points.size(); i += 3) {
    Vec3 p{extent.points[i], extent.points[i + 1], extent.points[i + 2]};
    Vec3 q{dot(x, p), dot(y, p), dot(z, p)};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], q[k]);
      hi[k] = std::max(hi[k], q[k]);
    }
  }
  Vec3 centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  double half_x = (hi[0] - lo[0]) / 2, half_y = (hi[1] - lo[1]) / 2;
  double usable = 0.9;  // 5 % margin on each side
  // The nearest face of the box must fit: distance from the camera to that face.
  double to_face =
      std::max(half_x * c.fx / (usable * width / 2.0), half_y * c.fy / (usable * height / 2.0));
  double distance = std::max(to_face, 1e-3) + (hi[2] - lo[2]) / 2;
  // Translation so that the centre lands at (0, 0, distance) in camera coordinates.
  c.translation = {-centre[0], -centre[1], distance - centre[2]};
  fit_depth_range(c, extent.points);
  return c;
}

void fit_depth_range(Camera& camera, std::span<const float> points) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (size_t i = 0; i + 2 < points.size(); i += 3) {
    double z = camera.to_camera({points[i], points[i + 1], points[i + 2]})[2];
    if (z <= 0) continue;
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  if (hi <= 0) return;
  camera.near = std::max(lo * 0.5, 1e-3);
  camera.far = hi * 1.5 + 1.0;
}

}  // namespace vkg::render
