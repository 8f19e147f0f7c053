#include "io/outputs.h"

#include <unistd.h>

#include "io/error.h"

namespace vkg::io {
namespace {

std::string named(const std::filesystem::path& path, const std::string& option) {
  return option.empty() ? path.string() : option + " " + path.string();
}

}  // namespace

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  // An option not given (make-keypoints --scripted has no --motion) names no file.
  if (a.empty() || b.empty()) return false;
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
  // Found now rather than after an hour of training (the temporary file goes there too).
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw InputError(name + ": folder " + folder.string() + " is not writable");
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

void check_output_folder(const std::filesystem::path& path, const std::string& option,
                         const std::vector<std::filesystem::path>& others) {
  const std::string name = named(path, option);
  if (path.empty()) throw InputError((option.empty() ? "output" : option) + ": empty path");
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_directory(status))
    throw InputError(name + ": exists and is not a folder; refusing to replace it");
  const auto folder = path.has_filename() ? path : path.parent_path();  // "kp/" is kp
  for (const auto& other : others) {
    if (other.empty()) continue;
    if (same_file(folder, other))
      throw InputError(name + ": is also an input or another output of this command");
    const auto parent =
        other.parent_path().empty() ? std::filesystem::path(".") : other.parent_path();
    if (same_file(parent, folder))
      throw InputError(name + ": holds " + other.string() +
                       ", an input or another output of this command; fill another folder");
  }
}

Outputs::Outputs(std::vector<std::filesystem::path> inputs) : inputs_(std::move(inputs)) {}

AtomicFile& Outputs::add(const std::filesystem::path& path, const std::string& option) {
  check_output_path(path, option);
  const std::string name = named(path, option);
  const auto folder = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  for (const auto& input : inputs_) {
    if (same_file(path, input))
      throw InputError(name + ": is also an input of this command; refusing to overwrite it");
    // A folder input is read file by file (train --data, fit --keypoints): an output among
    // them could replace one of its files, or be read back as one.
    std::error_code ec;
    if (!input.empty() && std::filesystem::is_directory(input, ec) && same_file(folder, input))
      throw InputError(name + ": is inside " + input.string() +
                       ", a folder this command reads; write outputs elsewhere");
  }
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
