#include "io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "io/error.h"

namespace vkg::io {
namespace {

// ".NAME.tmp-PID-RANDOM": the process number tells a later run whose file it was.
std::string temp_prefix(const std::filesystem::path& destination) {
  std::string prefix(1, '.');  // appended: GCC 12 warns falsely (-Wrestrict) on "." + name
  prefix += destination.filename().string();
  prefix += ".tmp-";
  return prefix;
}

std::filesystem::path temp_name_for(const std::filesystem::path& destination) {
  std::random_device rd;
  std::ostringstream name;
  name << temp_prefix(destination) << ::getpid() << "-" << std::hex << rd() << rd();
  return destination.parent_path() / name.str();
}

void sync_file(const std::filesystem::path& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path destination)
    : destination_(std::move(destination)), temp_(temp_name_for(destination_)) {
  auto folder = destination_.parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    throw InputError(destination_.string() + ": folder " + folder.string() + " does not exist");
  on_signal_ = RemoveOnSignal(temp_, false);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void AtomicFile::commit() {
  if (!std::filesystem::exists(temp_))
    throw std::runtime_error(destination_.string() + ": nothing was written");
  sync_file(temp_);
  std::error_code ec;
  std::filesystem::rename(temp_, destination_, ec);
  if (ec)
    throw std::runtime_error(destination_.string() + ": cannot rename into place: " + ec.message());
  on_signal_.release();
  committed_ = true;
}

void remove_stale_temps(const std::filesystem::path& destination) {
  const std::string prefix = temp_prefix(destination);
  auto folder =
      destination.parent_path().empty() ? std::filesystem::path(".") : destination.parent_path();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(prefix) || !entry.is_regular_file(ec)) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    // Only a writer that is gone: kill(pid, 0) fails with ESRCH for no such process.
    if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH)
      std::filesystem::remove(entry.path(), ec);
  }
}

void write_to(AtomicFile& file, const std::function<void(std::ostream&)>& write) {
  const std::string name = file.destination().string();
  std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(name + ": cannot open for writing");
  write(out);
  out.flush();
  if (!out) throw std::runtime_error(name + ": write failed (disk full?)");
}

void write_file_atomic(const std::filesystem::path& destination,
                       const std::function<void(std::ostream&)>& write) {
  AtomicFile file(destination);
  write_to(file, write);
  file.commit();
}

void write_file_atomic(const std::filesystem::path& destination, std::span<const std::byte> bytes) {
  write_file_atomic(destination, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace vkg::io
