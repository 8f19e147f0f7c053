#include "io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/error.h"

namespace vkg::io {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string() + ": " + what);
}

}  // namespace

InputFile::InputFile(const std::filesystem::path& path) : path_(path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer before fstat can refuse it.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    int error = errno;
    if (error == ENOENT) fail(path, "no such file");
    fail(path, std::string("cannot open: ") + std::strerror(error));
  }
  struct stat info {};
  if (::fstat(fd_, &info) != 0) {
    int error = errno;
    ::close(fd_);
    fail(path, std::string("cannot stat: ") + std::strerror(error));
  }
  if (!S_ISREG(info.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    if (S_ISDIR(info.st_mode)) fail(path, "is a directory, expected a file");
    fail(path, "is not a regular file (a FIFO, device or socket), expected a file");
  }
  // Back to blocking reads: a regular file never blocks, and libraries expect the default.
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  size_ = static_cast<size_t>(info.st_size);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

int InputFile::release() {
  int fd = fd_;
  fd_ = -1;
  return fd;
}

void InputFile::read_at(size_t offset, char* out, size_t count) const {
  size_t done = 0;
  while (done < count) {
    ssize_t got = ::pread(fd_, out + done, count - done, static_cast<off_t>(offset + done));
    if (got < 0) {
      if (errno == EINTR) continue;
      fail(path_, std::string("read failed: ") + std::strerror(errno));
    }
    if (got == 0)
      fail(path_, "ends after " + std::to_string(offset + done) + " bytes (it changed while read)");
    done += static_cast<size_t>(got);
  }
}

void require_regular_file(const std::filesystem::path& path) {
  InputFile file(path);
}

std::string read_file(const std::filesystem::path& path, size_t max_bytes) {
  InputFile file(path);
  if (file.size() > max_bytes)
    fail(path, "holds " + std::to_string(file.size()) + " bytes, more than the " +
                   std::to_string(max_bytes) + " this reader takes");
  std::string bytes(file.size(), '\0');
  file.read_at(0, bytes.data(), bytes.size());
  return bytes;
}

}  // namespace vkg::io
