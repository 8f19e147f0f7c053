#pragma once
// CPU reference of shaders/rgba_to_yuv420.comp, and the host's own conversion where it
// patches a few pixels of a GPU-converted frame (the visible mark): RGBA8 to yuv420p, BT.601
// limited range, chroma from the mean of each 2x2 block, in the shader's integer arithmetic.
#include <cstdint>
#include <span>

#include "render/camera.h"

namespace vkg::render::reference {

// Bytes of a width x height yuv420p frame: the Y plane, then U and V at half size each way.
inline size_t yuv420_bytes(uint32_t width, uint32_t height) {
  return size_t(width) * height * 3 / 2;
}

// Converts the pixels of `region` (even x, y, width and height) of `rgba` (width x height
// packed texels, r in the low byte) into `planes` (yuv420_bytes), leaving the rest as it is.
void rgba_to_yuv420(std::span<const uint32_t> rgba, uint32_t width, uint32_t height,
                    PixelRect region, std::span<uint8_t> planes);

}  // namespace vkg::render::reference
