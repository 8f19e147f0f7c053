#include "io/outputs.h"

#include "io/error.h"

namespace vkg::io {
namespace {

std::string named(const std::filesystem::path& path, const std::string& option) {
  return option.empty() ? path.string() : option + " " + path.string();
}

}  // namespace

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec))
    return std::filesystem::equivalent(a, b, ec);
  auto ca = std::filesystem::weakly_canonical(std::filesystem::absolute(a), ec);
  auto cb = std::filesystem::weakly_canonical(std::filesystem::absolute(b), ec);
  return !ec && ca == cb;
}

void check_output_path(const std::filesystem::path& path, const std::string& option) {
  const std::string name = named(path, option);
  if (path.empty()) throw InputError((option.empty() ? "output" : option) + ": empty path");
  if (!path.has_filename()) throw InputError(name + ": names a folder; expected a file name");
  std::error_code ec;
  auto folder = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  auto folder_status = std::filesystem::status(folder, ec);
  if (!std::filesystem::exists(folder_status))
    throw InputError(name + ": folder " + folder.string() + " does not exist");
  if (!std::filesystem::is_directory(folder_status))
    throw InputError(name + ": " + folder.string() + " is not a folder");
  auto status = std::filesystem::symlink_status(path, ec);
  if (std::filesystem::is_symlink(status)) status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return;
  if (std::filesystem::is_directory(status))
    throw InputError(name + ": is a folder; expected a file name");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(name +
                     ": exists and is not a regular file (a device, FIFO or socket); refusing to "
                     "replace it");
}

Outputs::Outputs(std::vector<std::filesystem::path> inputs) : inputs_(std::move(inputs)) {}

AtomicFile& Outputs::add(const std::filesystem::path& path, const std::string& option) {
  check_output_path(path, option);
  const std::string name = named(path, option);
  for (const auto& input : inputs_)
    if (same_file(path, input))
      throw InputError(name + ": is also an input of this command; refusing to overwrite it");
  for (const auto& [other, file] : files_)
    if (same_file(path, file->destination()))
      throw InputError(name + ": is also the output of " + other +
                       "; give each output its own file");
  files_.emplace_back(option.empty() ? path.string() : option, std::make_unique<AtomicFile>(path));
  return *files_.back().second;
}

void Outputs::commit() {
  for (auto& [option, file] : files_) file->commit();
}

}  // namespace vkg::io
