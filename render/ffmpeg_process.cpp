#include "render/ffmpeg_process.h"

#include <fcntl.h>
#include <spawn.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace vkg::render {

std::string ffmpeg_program() {
  const char* env = std::getenv("VKG_FFMPEG");
  return env && *env ? env : "ffmpeg";
}

pid_t spawn_ffmpeg(std::vector<std::string> args, const std::array<Redirect, 3>& streams) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  for (int s = 0; s < 3; ++s) {
    const Redirect& r = streams[size_t(s)];
    if (r.fd >= 0)
      posix_spawn_file_actions_adddup2(&actions, r.fd, s);
    else
      posix_spawn_file_actions_addopen(&actions, s, r.path.c_str(), r.flags, 0600);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  int status = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (status == ENOENT)
    throw std::runtime_error("cannot run '" + args[0] +
                             "': not found; install the Debian package ffmpeg");
  if (status != 0)
    throw std::runtime_error("cannot run '" + args[0] + "': " + std::strerror(status));
  return pid;
}

}  // namespace vkg::render
