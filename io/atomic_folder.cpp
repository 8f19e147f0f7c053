#include "io/atomic_folder.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "io/error.h"

namespace vkg::io {

AtomicFolder::AtomicFolder(std::filesystem::path destination)
    : destination_(destination.has_filename() ? std::move(destination)
                                              : destination.parent_path()) {  // "kp/" is kp
  const std::string name = destination_.string();
  std::error_code ec;
  if (std::filesystem::exists(destination_, ec) && !std::filesystem::is_directory(destination_, ec))
    throw InputError(name + ": exists and is not a folder; refusing to replace it");
  auto parent = destination_.parent_path();
  if (parent.empty()) parent = ".";
  std::filesystem::create_directories(parent, ec);  // as mkdir -p would
  if (!std::filesystem::is_directory(parent, ec))
    throw InputError(name + ": cannot make its folder " + parent.string());
  std::string hidden(1, '.');  // appended: GCC 12 warns falsely (-Wrestrict) on "." + name
  hidden += destination_.filename().string();
  hidden += ".tmp-XXXXXX";
  const std::string pattern = (parent / hidden).string();
  std::vector<char> made(pattern.begin(), pattern.end());
  made.push_back('\0');
  if (!::mkdtemp(made.data()))
    throw std::runtime_error(name + ": cannot make a folder beside it: " + std::strerror(errno));
  temp_ = made.data();
  on_signal_ = RemoveOnSignal(temp_, true);
  // mkdtemp makes it private; once in place it is an ordinary folder of the user's.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  std::filesystem::permissions(
      temp_, std::filesystem::perms::all & ~std::filesystem::perms(mask & 0777), ec);
}

AtomicFolder::~AtomicFolder() {
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove_all(temp_, ignored);
}

void AtomicFolder::commit() {
  std::error_code ec;
  if (!std::filesystem::exists(destination_, ec) || std::filesystem::is_empty(destination_, ec)) {
    std::filesystem::rename(temp_, destination_, ec);
    if (ec)
      throw std::runtime_error(destination_.string() +
                               ": cannot rename into place: " + ec.message());
  } else {
    for (const auto& entry : std::filesystem::directory_iterator(temp_)) {
      std::filesystem::rename(entry.path(), destination_ / entry.path().filename(), ec);
      if (ec)
        throw std::runtime_error(destination_.string() + ": cannot move " +
                                 entry.path().filename().string() + " in: " + ec.message());
    }
    std::filesystem::remove(temp_, ec);
  }
  on_signal_.release();
  committed_ = true;
}

}  // namespace vkg::io
