#include "render/video.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>
#include <vector>

#include "render/ffmpeg_process.h"

namespace vkg::render {
namespace {

std::string unique_suffix() {
  std::random_device rd;
  return std::to_string(getpid()) + "-" + std::to_string(rd());
}

// The last non-empty line ffmpeg wrote to its log.
std::string last_line(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// How long ffmpeg may read nothing before it is taken for hung: VKG_FFMPEG_STALL_SECONDS, or
// a minute (an encoder keeps reading its input; even an 8K frame takes seconds, not minutes).
int stall_milliseconds() {
  const char* text = std::getenv("VKG_FFMPEG_STALL_SECONDS");
  const double seconds = text && *text ? std::atof(text) : 60.0;
  return int(std::clamp(seconds, 0.001, 86400.0) * 1000);
}

// ffmpeg's exit status alone is not trusted: an MP4 it finished has ftyp, moov and mdat boxes
// at the top level (the box sizes chain through the whole file).
bool is_complete_mp4(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) return false;
  bool ftyp = false, moov = false, mdat = false;
  for (uint64_t at = 0; at < size;) {
    unsigned char header[16];
    in.seekg(std::streamoff(at));
    if (!in.read(reinterpret_cast<char*>(header), 8)) return false;
    uint64_t box = uint64_t(header[0]) << 24 | uint64_t(header[1]) << 16 |
                   uint64_t(header[2]) << 8 | header[3];
    const std::string type(reinterpret_cast<const char*>(header + 4), 4);
    if (box == 1) {  // a 64-bit size follows
      if (!in.read(reinterpret_cast<char*>(header + 8), 8)) return false;
      box = 0;
      for (int i = 8; i < 16; ++i) box = box << 8 | header[i];
    } else if (box == 0) {
      box = size - at;  // to the end of the file
    }
    if (box < 8 || box > size - at) return false;
    ftyp |= type == "ftyp";
    moov |= type == "moov";
    mdat |= type == "mdat";
    at += box;
  }
  return ftyp && moov && mdat;
}

std::string format_fps(double fps) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", fps);
  return text;
}

}  // namespace

VideoWriter::VideoWriter(std::filesystem::path destination, VideoSettings settings)
    : destination_(std::move(destination)), settings_(std::move(settings)) {
  if (settings_.width % 2 || settings_.height % 2)
    throw std::invalid_argument("an H.264 yuv420p video needs an even width and height, got " +
                                std::to_string(settings_.width) + "x" +
                                std::to_string(settings_.height));
  std::filesystem::path folder = destination_.parent_path();
  if (folder.empty()) folder = ".";
  std::string suffix = unique_suffix();
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on a prepended literal here.
  std::string temp_name(1, '.');
  temp_name += destination_.filename().string();
  temp_name += ".tmp-";
  temp_name += suffix;
  temp_name += ".mp4";
  temp_ = folder / temp_name;
  log_ = std::filesystem::temp_directory_path() / ("vkgesture-ffmpeg-" + suffix + ".log");

  std::vector<std::string> args = {
      ffmpeg_program(),
      "-hide_banner",
      "-loglevel",
      "error",
      "-nostdin",
      "-y",
      "-f",
      "rawvideo",
      "-pix_fmt",
      settings_.yuv420_input ? "yuv420p" : "rgba",
      "-s",
      std::to_string(settings_.width) + "x" + std::to_string(settings_.height),
      "-framerate",
      format_fps(settings_.fps),
      "-i",
      "pipe:0"};
  if (!settings_.audio.empty()) args.insert(args.end(), {"-i", settings_.audio.string()});
  args.insert(args.end(), {"-map", "0:v"});
  if (!settings_.audio.empty())
    args.insert(args.end(), {"-map", "1:a", "-c:a", "aac", "-b:a", "128k"});
  args.insert(args.end(), {"-c:v", "libx264", "-preset", settings_.preset, "-crf",
                           std::to_string(settings_.crf), "-pix_fmt", "yuv420p", "-movflags",
                           "+faststart", "-metadata", "comment=" + settings_.tag, "-metadata",
                           "description=" + settings_.tag, "-f", "mp4", temp_.string()});

  temp_on_signal_ = io::RemoveOnSignal(temp_, false);
  log_on_signal_ = io::RemoveOnSignal(log_, false);
  int fds[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
    throw std::runtime_error(std::string("socketpair for ffmpeg: ") + std::strerror(errno));
  try {
    pid_ = spawn_ffmpeg(args, {Redirect{fds[1]}, Redirect{-1, "/dev/null", O_WRONLY},
                               Redirect{-1, log_.string(), O_WRONLY | O_CREAT | O_TRUNC}});
  } catch (...) {
    close(fds[0]);
    close(fds[1]);
    std::filesystem::remove(log_);
    throw;
  }
  close(fds[1]);
  socket_ = fds[0];
  kill_on_signal_ = io::RemoveOnSignal(pid_);
}

VideoWriter::~VideoWriter() {
  if (socket_ >= 0) close(socket_);
  if (pid_ > 0) {
    if (!finished_) kill(pid_, SIGKILL);
    int status;
    waitpid(pid_, &status, 0);
  }
  std::error_code ignored;
  std::filesystem::remove(temp_, ignored);
  std::filesystem::remove(log_, ignored);
}

void VideoWriter::fail(const std::string& what) {
  if (socket_ >= 0) close(socket_);
  socket_ = -1;
  int status = wait_for_exit();
  std::string detail = last_line(log_);
  std::string exit = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                       : "was killed by signal " + std::to_string(WTERMSIG(status));
  std::error_code ignored;
  std::filesystem::remove(temp_, ignored);
  throw std::runtime_error("ffmpeg " + exit + " " + what + " writing " + destination_.string() +
                           " (no file written)" + (detail.empty() ? "" : ": " + detail));
}

int VideoWriter::wait_for_exit() {
  int status = 0;
  if (pid_ > 0) {
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    kill_on_signal_.release();  // reaped: the number may be another process's next
    pid_ = -1;
  }
  return status;
}

void VideoWriter::write(std::span<const std::byte> rgba) {
  if (finished_ || socket_ < 0) throw std::logic_error("VideoWriter: write after finish");
  size_t pixels = size_t(settings_.width) * settings_.height;
  size_t want = settings_.yuv420_input ? pixels * 3 / 2 : pixels * 4;
  if (rgba.size() != want)
    throw std::invalid_argument("VideoWriter: frame of " + std::to_string(rgba.size()) +
                                " bytes, expected " + std::to_string(want));
  const std::byte* p = rgba.data();
  size_t left = rgba.size();
  while (left > 0) {
    pollfd ready{socket_, POLLOUT, 0};
    const int polled = poll(&ready, 1, stall_milliseconds());
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) {
      kill(pid_, SIGKILL);  // hung: it would never exit on its own
      char waited[32];
      std::snprintf(waited, sizeof waited, "%g", stall_milliseconds() / 1000.0);
      fail(std::string("(it read nothing for ") + waited + " s: hung) after " +
           std::to_string(frames_) + " frames");
    }
    ssize_t n = send(socket_, p, left, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("after " + std::to_string(frames_) + " frames");
    p += n;
    left -= size_t(n);
  }
  ++frames_;
}

void VideoWriter::finish() {
  if (finished_) return;
  shutdown(socket_, SHUT_WR);
  close(socket_);
  socket_ = -1;
  int status = wait_for_exit();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string detail = last_line(log_);
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
    throw std::runtime_error("ffmpeg failed at the end of " + std::to_string(frames_) +
                             " frames writing " + destination_.string() + " (no file written)" +
                             (detail.empty() ? "" : ": " + detail));
  }
  if (!is_complete_mp4(temp_)) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
    throw std::runtime_error(
        "ffmpeg exited cleanly but wrote no complete MP4 (no ftyp, moov and "
        "mdat boxes) for " +
        destination_.string() + " (no file written)");
  }
  std::filesystem::rename(temp_, destination_);
  temp_on_signal_.release();
  finished_ = true;
}

}  // namespace vkg::render
