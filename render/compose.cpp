#include "render/compose.h"

#include <algorithm>
#include <cmath>

#include "render/keypoints.h"

namespace vkg::render {

void compose_frame(Picture& frame, int64_t t, FrameOverlays& overlays) {
  if (overlays.still) composite_over(frame, overlays.clear, *overlays.still);
  if (overlays.footage) composite_over(frame, overlays.clear, overlays.footage->next());
  if (t >= 0 && size_t(t) < overlays.keypoints.size())
    draw_keypoints(frame, overlays.keypoints[size_t(t)]);
  if (overlays.mark) draw_mark(frame);
}

void write_pass_png(Pass pass, const std::filesystem::path& path, uint32_t width, uint32_t height,
                    std::span<const std::byte> pixels) {
  const float* f = reinterpret_cast<const float*>(pixels.data());
  const size_t n = size_t(width) * height;
  if (pass == Pass::Depth) {
    std::vector<uint16_t> mm(n);
    for (size_t i = 0; i < n; ++i)
      mm[i] =
          f[4 * i + 3] > 0.5f ? uint16_t(std::clamp(std::lround(f[4 * i] * 1000), 1L, 65535L)) : 0;
    write_png16(path, width, height, mm);
    return;
  }
  Picture p{width, height, std::vector<std::byte>(n * 4)};
  auto* out = reinterpret_cast<uint8_t*>(p.rgba.data());
  for (size_t i = 0; i < n; ++i) {
    const bool body = f[4 * i + 3] > 0.5f;
    for (int k = 0; k < 3; ++k) {
      const float v = pass == Pass::Normal ? (f[4 * i + k] + 1) * 127.5f : f[4 * i] + 1;
      out[4 * i + k] = body ? uint8_t(std::clamp(std::lround(v), 0L, 255L)) : 0;
    }
    out[4 * i + 3] = 255;
  }
  write_png(path, p);
}

}  // namespace vkg::render
