#pragma once
// Starting the ffmpeg that video.h and video_reader.h talk to: the program named by
// VKG_FFMPEG (default: ffmpeg on PATH), with each standard stream redirected to a file
// descriptor of ours or to a file it opens.
#include <sys/types.h>

#include <array>
#include <string>
#include <vector>

namespace vkg::render {

// "ffmpeg", or VKG_FFMPEG when it is set and not empty.
std::string ffmpeg_program();

// Where one standard stream of the child goes: a descriptor (dup'ed onto it) or a path.
struct Redirect {
  int fd = -1;
  std::string path;  // used when fd < 0
  int flags = 0;     // open() flags for the path
};

// Spawns args[0] (searched on PATH) with stdin, stdout, stderr redirected as given and
// returns its pid. Throws std::runtime_error naming the program when it cannot start
// (for a missing one: "install the Debian package ffmpeg").
pid_t spawn_ffmpeg(std::vector<std::string> args, const std::array<Redirect, 3>& streams);

}  // namespace vkg::render
