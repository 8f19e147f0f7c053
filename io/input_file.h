#pragma once
// Opening what a user names as an input. Only regular files are read (symlinks to them are
// followed): a FIFO would block forever, /dev/zero would read without end and a directory
// gives messages that say nothing, so each is refused with one clear InputError instead.
// Every reader opens its files through here, or calls require_regular_file() first when a
// library (libsndfile) insists on opening the path itself.
#include <cstddef>
#include <filesystem>
#include <string>

namespace vkg::io {

// A read-only descriptor of a regular file, closed on destruction.
class InputFile {
 public:
  // Throws vkg::InputError "<path>: no such file", "...: is a directory, expected a file",
  // "...: is not a regular file (a FIFO, device or socket)" or "...: cannot open: <why>".
  explicit InputFile(const std::filesystem::path& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  int fd() const { return fd_; }
  size_t size() const { return size_; }  // at open time
  const std::filesystem::path& path() const { return path_; }
  // Hands the descriptor over (to libzip's zip_fdopen); the object no longer closes it.
  int release();
  // Reads exactly `count` bytes at `offset` into `out`; throws naming the file when the file
  // ends first (it shrank) or the read fails.
  void read_at(size_t offset, char* out, size_t count) const;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  size_t size_ = 0;
};

// The same checks without keeping the file open.
void require_regular_file(const std::filesystem::path& path);

// Reads a whole regular file; throws (InputError) when it is not one or holds more than
// max_bytes.
std::string read_file(const std::filesystem::path& path, size_t max_bytes = size_t(1) << 34);

}  // namespace vkg::io
