#pragma once
// A folder of outputs that appears complete or not at all (make-keypoints --out kp/,
// render --pass normal --out maps/): files are written into a private folder beside the
// destination (removed on failure and on SIGINT/SIGTERM/SIGHUP); commit() renames it into
// place when the destination does not exist or is empty, and otherwise moves its files in
// one by one (each rename atomic, none needing disk space) so that what else the destination
// holds stays. A failure while writing, a full disk say, leaves the destination as it was.
#include <filesystem>

#include "io/remove_on_signal.h"

namespace vkg::io {

class AtomicFolder {
 public:
  // Makes the destination's parent folders; throws vkg::InputError when the destination is
  // something other than a folder or its parent cannot be made.
  explicit AtomicFolder(std::filesystem::path destination);
  ~AtomicFolder();  // removes the temporary folder unless commit() ran
  AtomicFolder(const AtomicFolder&) = delete;
  AtomicFolder& operator=(const AtomicFolder&) = delete;

  // Where the files go until commit().
  const std::filesystem::path& temp_path() const { return temp_; }
  void commit();

 private:
  std::filesystem::path destination_, temp_;
  RemoveOnSignal on_signal_;
  bool committed_ = false;
};

}  // namespace vkg::io
