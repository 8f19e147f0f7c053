#pragma once
// What the speak, demo and bring-your-own-speaker tests share: running vkgesture (or any
// shell command) with its output captured, a scratch folder per test binary, and ffprobe's
// view of an MP4's streams.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace vkg::test {

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr together
};

inline Result shell(const std::string& command) {
  FILE* pipe = popen(("( " + command + " ) 2>&1").c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline std::string vkgesture() {
  return VKGESTURE_BINARY;
}

// Made afresh once per process and removed when it exits (a demo folder is ~100 MB).
inline const std::filesystem::path& scratch(const std::string& name) {
  struct Folder {
    std::filesystem::path path;
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder dir{[&] {
    auto d = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }()};
  return dir.path;
}

struct Stream {
  std::string codec;
  long long frames = -1;  // nb_frames
  double duration = -1;   // seconds
  int width = 0, height = 0;
};

// Every stream of the file, video and audio, as ffprobe reports them.
inline std::vector<Stream> probe_streams(const std::filesystem::path& video) {
  const Result r = shell(
      "ffprobe -v error -show_entries stream=codec_name,nb_frames,duration,width,height "
      "-of csv=p=0:nk=0 '" +
      video.string() + "'");
  std::vector<Stream> streams;
  std::istringstream lines(r.output);
  std::string line;
  while (std::getline(lines, line)) {
    Stream s;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) {
      const auto eq = field.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = field.substr(0, eq), value = field.substr(eq + 1);
      if (key == "codec_name") s.codec = value;
      if (key == "nb_frames" && value != "N/A") s.frames = std::atoll(value.c_str());
      if (key == "duration" && value != "N/A") s.duration = std::atof(value.c_str());
      if (key == "width") s.width = std::atoi(value.c_str());
      if (key == "height") s.height = std::atoi(value.c_str());
    }
    streams.push_back(s);
  }
  return streams;
}

inline const Stream* find_stream(const std::vector<Stream>& streams, const std::string& codec) {
  for (const Stream& s : streams)
    if (s.codec == codec) return &s;
  return nullptr;
}

}  // namespace vkg::test
