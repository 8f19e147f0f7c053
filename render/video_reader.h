#pragma once
// Frames of a video decoded by an ffmpeg process (RGBA, scaled to the render size), for
// compositing the render over footage. After the last frame the last one is held.
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "render/pictures.h"

namespace vkg::render {

class VideoReader {
 public:
  VideoReader(const std::filesystem::path& video, uint32_t width, uint32_t height, double fps);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  // The next frame (at the render's frame rate). Throws vkg::InputError when the video
  // yields no frame at all.
  const Picture& next();

 private:
  std::filesystem::path path_;
  Picture frame_;
  std::vector<std::byte> incoming_;  // the frame being read, swapped with frame_ once whole
  pid_t pid_ = -1;
  int pipe_ = -1;
  int64_t frames_ = 0;
  bool ended_ = false;
};

}  // namespace vkg::render
