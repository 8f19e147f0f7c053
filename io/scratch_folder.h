#pragma once
// A private scratch folder: made fresh by mkdtemp under $TMPDIR (or /tmp) with a random
// name and mode 0700, so nobody else can have planted it or a symbolic link in its place,
// and removed on every way out: the destructor, and SIGINT/SIGTERM/SIGHUP
// (io/remove_on_signal.h).
#include <filesystem>
#include <string>

#include "io/remove_on_signal.h"

namespace vkg::io {

class ScratchFolder {
 public:
  // `prefix` starts the folder's name ("vkgesture-speak-").
  explicit ScratchFolder(const std::string& prefix);
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  RemoveOnSignal on_signal_;
};

}  // namespace vkg::io
