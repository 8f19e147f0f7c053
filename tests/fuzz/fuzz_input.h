#pragma once
// Shared by the fuzz targets: readers that open files by path get the fuzzer's bytes
// through a scratch file, and only vkg::InputError counts as a proper answer to bad input;
// any other exception escapes and is reported (a crash for libFuzzer, a failure in replay).
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace vkg::fuzz {

// One scratch folder per process.
inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    auto dir = std::filesystem::temp_directory_path() / ("vkg_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir;
  }();
  return folder;
}

// One scratch file per process, rewritten for each input; `suffix` picks how readers
// that look at the extension see it.
inline std::filesystem::path scratch_file(const uint8_t* data, size_t size,
                                          const std::string& suffix) {
  auto path = scratch_folder() / ("input" + suffix);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace vkg::fuzz
