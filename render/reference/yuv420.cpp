#include "render/reference/yuv420.h"

#include <stdexcept>

namespace vkg::render::reference {
namespace {

struct Rgb {
  int r, g, b;
};

Rgb rgb(uint32_t texel) {
  return {int(texel & 255u), int((texel >> 8) & 255u), int((texel >> 16) & 255u)};
}

}  // namespace

void rgba_to_yuv420(std::span<const uint32_t> rgba, uint32_t width, uint32_t height,
                    PixelRect region, std::span<uint8_t> planes) {
  if (width % 2 || height % 2 || region.x % 2 || region.y % 2 || region.width % 2 ||
      region.height % 2)
    throw std::invalid_argument("rgba_to_yuv420: sizes and the region must be even");
  if (rgba.size() != size_t(width) * height || planes.size() != yuv420_bytes(width, height) ||
      uint64_t(region.x) + region.width > width || uint64_t(region.y) + region.height > height)
    throw std::invalid_argument("rgba_to_yuv420: buffers or region do not fit the frame");
  uint8_t* y_plane = planes.data();
  uint8_t* u_plane = y_plane + size_t(width) * height;
  uint8_t* v_plane = u_plane + size_t(width / 2) * (height / 2);
  for (uint32_t y = region.y; y < region.y + region.height; ++y)
    for (uint32_t x = region.x; x < region.x + region.width; ++x) {
      Rgb c = rgb(rgba[size_t(y) * width + x]);
      y_plane[size_t(y) * width + x] =
          uint8_t((16829 * c.r + 33039 * c.g + 6416 * c.b + (16 << 16) + (1 << 15)) >> 16);
    }
  for (uint32_t y = region.y / 2; y < (region.y + region.height) / 2; ++y)
    for (uint32_t x = region.x / 2; x < (region.x + region.width) / 2; ++x) {
      Rgb s{0, 0, 0};
      for (uint32_t dy = 0; dy < 2; ++dy)
        for (uint32_t dx = 0; dx < 2; ++dx) {
          Rgb c = rgb(rgba[size_t(2 * y + dy) * width + 2 * x + dx]);
          s = {s.r + c.r, s.g + c.g, s.b + c.b};
        }
      size_t at = size_t(y) * (width / 2) + x;
      u_plane[at] =
          uint8_t((-9714 * s.r - 19070 * s.g + 28784 * s.b + (128 << 18) + (1 << 17)) >> 18);
      v_plane[at] =
          uint8_t((28784 * s.r - 24103 * s.g - 4681 * s.b + (128 << 18) + (1 << 17)) >> 18);
    }
}

}  // namespace vkg::render::reference
