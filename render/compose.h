#pragma once
// What the host adds to a rendered frame before it is written (`render`'s compositing): a
// still or a video behind the body (fitting QA), the tracked person's keypoints over it, and
// the "generated" mark; and the conditioning passes turned into pictures.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "fitting/openpose.h"
#include "render/pictures.h"
#include "render/raster.h"
#include "render/video_reader.h"

namespace vkg::render {

struct FrameOverlays {
  std::array<float, 3>
      clear{};  // the colour the frame was rendered over, which a backdrop replaces
  std::optional<Picture> still;                     // behind the body, every frame
  std::unique_ptr<VideoReader> footage;             // behind the body, a frame per frame
  std::vector<fitting::PersonKeypoints> keypoints;  // drawn over frame t while t has some
  bool mark = true;
  // Only the mark, which the GPU path draws itself (render_motion's RenderJob::mark).
  bool only_mark() const { return !still && !footage && keypoints.empty(); }
};

// `frame` (frame t of the video) with the overlays drawn, in that order.
void compose_frame(Picture& frame, int64_t t, FrameOverlays& overlays);

// A conditioning pass's float pixels (RGBA32F) as a picture: normals as (n + 1) / 2 in RGB,
// depth in millimetres (16-bit), part labels + 1 (0 is the background).
void write_pass_png(Pass pass, const std::filesystem::path& path, uint32_t width, uint32_t height,
                    std::span<const std::byte> pixels);

}  // namespace vkg::render
