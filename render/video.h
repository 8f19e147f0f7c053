#pragma once
// An MP4 written by an ffmpeg process: raw frames (RGBA, or yuv420p converted beforehand
// on the GPU) go down a socket to its stdin and it encodes H.264 (yuv420p, +faststart), muxing the
// speech as AAC when an audio file is given. ffmpeg writes a temporary file beside the destination;
// finish() renames it into place only after ffmpeg exited cleanly, so a failure never leaves a file
// under the final name. VKG_FFMPEG names another ffmpeg binary (default: ffmpeg on PATH).
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "io/remove_on_signal.h"

namespace vkg::render {

struct VideoSettings {
  uint32_t width = 1080, height = 1080;  // even (yuv420p)
  double fps = 30;
  std::filesystem::path audio;  // empty: no audio stream
  // Frames given as yuv420p (BT.601 limited range, render/yuv420.h) rather than RGBA: ffmpeg
  // then encodes them as they are, with no conversion of its own.
  bool yuv420_input = false;
  std::string preset = "veryfast";
  int crf = 18;
  // The MP4 `comment` and `description` tags.
  std::string tag = "made by vkgesture; synthetic content: a generated video, not a recording";
};

class VideoWriter {
 public:
  VideoWriter(std::filesystem::path destination, VideoSettings settings);
  ~VideoWriter();  // kills a still-running ffmpeg and removes the temporary file
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // One frame, rows top to bottom: width*height RGBA8, or the Y, U and V planes
  // (width*height*3/2 bytes) with yuv420_input.
  void write(std::span<const std::byte> rgba);
  // Closes the stream, waits for ffmpeg and renames the file into place.
  void finish();
  int64_t frames_written() const { return frames_; }

 private:
  [[noreturn]] void fail(const std::string& what);
  int wait_for_exit();

  std::filesystem::path destination_, temp_, log_;
  VideoSettings settings_;
  pid_t pid_ = -1;
  int socket_ = -1;
  int64_t frames_ = 0;
  bool finished_ = false;
  // An interrupted command kills ffmpeg and removes its partial file and its log.
  io::RemoveOnSignal kill_on_signal_, temp_on_signal_, log_on_signal_;
};

}  // namespace vkg::render
