#pragma once
// Frames as pictures: PNG files (written atomically), the visible "generated" mark, and
// compositing a rendered frame over a background image.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "render/camera.h"

namespace vkg::render {

// An RGBA8 picture, rows top to bottom.
struct Picture {
  uint32_t width = 0, height = 0;
  std::vector<std::byte> rgba;
};

// Writes RGB (alpha dropped) as an 8-bit PNG.
void write_png(const std::filesystem::path& path, const Picture& picture);
// Writes one channel of 16-bit values as a grey PNG.
void write_png16(const std::filesystem::path& path, uint32_t width, uint32_t height,
                 std::span<const uint16_t> values);
// Reads any image OpenCV decodes, resized to width x height (alpha 255).
Picture read_picture(const std::filesystem::path& path, uint32_t width, uint32_t height);

// Draws "generated" in the bottom-right corner: white letters on a dark box, sized with
// the frame (or as for a frame `sized_for` pixels high, when not 0), so that every
// rendered video shows it is synthetic.
void draw_mark(Picture& frame, uint32_t sized_for = 0);
// The pixels draw_mark changes in a width x height frame (sized as there): its box, clipped.
PixelRect mark_box(uint32_t width, uint32_t height, uint32_t sized_for = 0);
// The height of the mark's box as draw_mark sizes it for a frame `sized_for` pixels high.
uint32_t mark_height(uint32_t sized_for);

// `frame` was rendered over the clear colour `clear` (its alpha is the body's coverage);
// replaces that clear colour by `background`, keeping antialiased edges.
void composite_over(Picture& frame, const std::array<float, 3>& clear, const Picture& background);

}  // namespace vkg::render
