#pragma once
// Writes that never leave a half file: data goes to a temporary file in the destination
// folder, and only a complete file is renamed over the destination.
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>
#include <string>

#include "io/input_file.h"  // read_file, for the callers that found it here
#include "io/remove_on_signal.h"

namespace vkg::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path destination);
  ~AtomicFile();  // removes the temporary file unless commit() ran
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where the writer puts the bytes (for libraries that open files by path, like libzip).
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& destination() const { return destination_; }
  // Flushes to disk and renames the temporary file over the destination.
  void commit();

 private:
  std::filesystem::path destination_;
  std::filesystem::path temp_;
  RemoveOnSignal on_signal_;  // an interrupted command leaves no temporary file
  bool committed_ = false;
};

// Removes the temporary files of `destination` left by a process that no longer runs (one
// killed by SIGKILL mid-write; the signals it can handle clean up themselves).
void remove_stale_temps(const std::filesystem::path& destination);

// Streams `write` into the temporary file of `file` without committing it (for a set of
// outputs committed together, io/outputs.h); throws naming the destination.
void write_to(AtomicFile& file, const std::function<void(std::ostream&)>& write);

// Streams `write` into a temporary file and commits it; throws naming the destination.
void write_file_atomic(const std::filesystem::path& destination,
                       const std::function<void(std::ostream&)>& write);
void write_file_atomic(const std::filesystem::path& destination, std::span<const std::byte> bytes);

}  // namespace vkg::io
