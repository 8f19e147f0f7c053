#include "render/video_reader.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/error.h"
#include "render/ffmpeg_process.h"

namespace vkg::render {

VideoReader::VideoReader(const std::filesystem::path& video, uint32_t width, uint32_t height,
                         double fps)
    : path_(video), frame_{width, height, std::vector<std::byte>(size_t(width) * height * 4)} {
  if (!std::filesystem::is_regular_file(video))
    throw InputError(video.string() + ": no such video file");
  char rate[32];
  std::snprintf(rate, sizeof(rate), "%.6g", fps);
  std::vector<std::string> args = {
      ffmpeg_program(),
      "-hide_banner",
      "-loglevel",
      "error",
      "-nostdin",
      "-i",
      video.string(),
      "-vf",
      "fps=" + std::string(rate) + ",scale=" + std::to_string(width) + ":" + std::to_string(height),
      "-f",
      "rawvideo",
      "-pix_fmt",
      "rgba",
      "-"};
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe for ffmpeg: ") + std::strerror(errno));
  try {
    pid_ = spawn_ffmpeg(args, {Redirect{-1, "/dev/null", O_RDONLY}, Redirect{fds[1]},
                               Redirect{-1, "/dev/null", O_WRONLY}});
  } catch (...) {
    close(fds[0]);
    close(fds[1]);
    throw;
  }
  close(fds[1]);
  pipe_ = fds[0];
}

VideoReader::~VideoReader() {
  if (pipe_ >= 0) close(pipe_);
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    int status;
    waitpid(pid_, &status, 0);
  }
}

const Picture& VideoReader::next() {
  if (ended_) return frame_;
  std::vector<std::byte>& buffer = incoming_;
  buffer.resize(frame_.rgba.size());
  size_t got = 0;
  while (got < buffer.size()) {
    ssize_t n = read(pipe_, buffer.data() + got, buffer.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += size_t(n);
  }
  if (got < buffer.size()) {
    ended_ = true;
    if (frames_ == 0)
      throw InputError(path_.string() + ": no video frame could be decoded from it");
    return frame_;  // hold the last frame
  }
  frame_.rgba.swap(buffer);
  ++frames_;
  return frame_;
}

}  // namespace vkg::render
