#include "render/video_reader.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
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

extern char** environ;

namespace vkg::render {

VideoReader::VideoReader(const std::filesystem::path& video, uint32_t width, uint32_t height,
                         double fps)
    : path_(video), frame_{width, height, std::vector<std::byte>(size_t(width) * height * 4)} {
  if (!std::filesystem::is_regular_file(video))
    throw InputError(video.string() + ": no such video file");
  const char* env = std::getenv("VKG_FFMPEG");
  char rate[32];
  std::snprintf(rate, sizeof(rate), "%.6g", fps);
  std::vector<std::string> args = {
      env && *env ? env : "ffmpeg",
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
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int status = posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (status != 0) {
    close(fds[0]);
    pid_ = -1;
    throw std::runtime_error("cannot run '" + args[0] + "'" +
                             (status == ENOENT ? ": not found; install the Debian package ffmpeg"
                                               : std::string(": ") + std::strerror(status)));
  }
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
  std::vector<std::byte> buffer(frame_.rgba.size());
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
