#pragma once
// The outputs of one command, checked before any work is done and committed together at
// the end. An output may not be one of the command's inputs, a file in a folder it reads,
// or another of its outputs (skin --motion m.npz --out m.npz would destroy the motion), must
// name a file in an
// existing folder, and is refused when something other than a regular file is there (a
// device node, FIFO or folder is never replaced). Each output is written to a temporary
// file beside it; commit() renames them all into place only once every one was written, so
// a failure leaves the old files (or none) and never a partial set.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "io/atomic_file.h"

namespace vkg::io {

// The checks above for one destination, without reserving it; `option` names it in
// messages ("--out"). Throws vkg::InputError.
void check_output_path(const std::filesystem::path& path, const std::string& option);

// The checks for a folder a command fills (make-keypoints --out kp): not something other
// than a folder, not one of `others` (the command's inputs and other outputs) and not holding
// one of them. Throws vkg::InputError.
void check_output_folder(const std::filesystem::path& path, const std::string& option,
                         const std::vector<std::filesystem::path>& others);

// True when both name the same file (existing: same inode; otherwise the same absolute path
// once symbolic links in the existing part are resolved).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

class Outputs {
 public:
  // `inputs`: every file the command reads; empty paths (options not given) name none.
  explicit Outputs(std::vector<std::filesystem::path> inputs = {});
  // Checks `path` and reserves its temporary file; the reference stays valid.
  AtomicFile& add(const std::filesystem::path& path, const std::string& option);
  // Renames every output into place, in the order they were added.
  void commit();

 private:
  std::vector<std::filesystem::path> inputs_;
  std::vector<std::pair<std::string, std::unique_ptr<AtomicFile>>> files_;
};

}  // namespace vkg::io
