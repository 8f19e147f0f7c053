#pragma once
// Pinhole cameras in the OpenCV convention: camera axes x right, y down, z forward; pixel
// (i, j) has its centre at u = i, v = j; a world point p maps to q = R p + t, then
// u = fx q.x / q.z + cx, v = fy q.y / q.z + cy.
//
// The fitting camera is the one fitting/ assumes: identity pose (a motion's `trans` already
// puts the body in camera coordinates), focal 5000 px at 1080x1080 (scaled with the image
// height), principal point at the image centre. The framing camera looks at the body's
// front from far enough that every sampled point of the motion fits the frame, whatever
// frame the motion is expressed in; the orbit camera is the framing camera turned about the
// body's up axis.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace vkg::render {

using Vec3 = std::array<double, 3>;

struct Camera {
  uint32_t width = 1080, height = 1080;
  double fx = 5000, fy = 5000, cx = 540, cy = 540;
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // world -> camera, row-major
  Vec3 translation{};
  double near = 0.1, far = 100;  // the depth range kept, metres along z

  Vec3 to_camera(const Vec3& p) const;
  std::array<double, 2> project(const Vec3& p) const;  // meaningful for points with z > 0
};

Camera fitting_camera(uint32_t width, uint32_t height);

// Whole pixels: columns [x, x + width), rows [y, y + height); empty when either size is 0.
struct PixelRect {
  uint32_t x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width == 0 || height == 0; }
  bool operator==(const PixelRect&) const = default;
};

// The smallest rectangle holding both.
PixelRect unite(const PixelRect& a, const PixelRect& b);

// The pixels that triangles with corners among `points` (xyz, each `stride` floats after the
// previous one) can touch in `camera`'s image: the bounding box of their projections grown
// by 2 pixels (multisample positions and float rounding) and clipped to the image. A
// triangle whose corners are all in front of the camera projects inside its corners'
// projections, whatever the near and far planes clip; when a point is not in front of the
// camera (or not finite) the answer is the whole image.
PixelRect covered_pixels(const Camera& camera, std::span<const float> points, size_t stride = 3);

// What a framing camera needs to know about a motion: sample points of the posed surface
// over the clip (world coordinates) and the body's up and forward directions.
struct MotionExtent {
  std::span<const float> points;  // xyz triples
  Vec3 up{0, 1, 0};
  Vec3 forward{0, 0, 1};
};

// The camera looks at the centre of the points' box along -forward (azimuth turns it about
// `up`), image up = `up`, with a margin of 5 % on each side.
Camera framing_camera(const MotionExtent& extent, uint32_t width, uint32_t height,
                      double azimuth = 0);

// Sets near/far to hold every point in front of the camera (with slack); a camera that sees
// none of them keeps its range.
void fit_depth_range(Camera& camera, std::span<const float> points);

}  // namespace vkg::render
