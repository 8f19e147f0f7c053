#include "io/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace vkg::io {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("vkg_atomic_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

size_t file_count(const std::filesystem::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] auto& entry : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, ReplacesTheDestinationWhole) {
  auto dir = fresh_dir("replace");
  std::ofstream(dir / "out.bin") << "old";
  std::string data = "new contents";
  write_file_atomic(dir / "out.bin", std::as_bytes(std::span(data)));
  EXPECT_EQ(read_file(dir / "out.bin"), data);
  EXPECT_EQ(file_count(dir), 1u);
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  auto dir = fresh_dir("fail");
  std::ofstream(dir / "out.bin") << "old";
  EXPECT_THROW(write_file_atomic(dir / "out.bin",
                                 [](std::ostream& out) {
                                   out << "half";
                                   throw std::runtime_error("writer failed");
                                 }),
               std::runtime_error);
  EXPECT_EQ(read_file(dir / "out.bin"), "old");
  EXPECT_EQ(file_count(dir), 1u);
}

TEST(AtomicFile, MissingFolderIsAClearError) {
  try {
    write_file_atomic("/nonexistent-folder/x.npy", [](std::ostream&) {});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
  EXPECT_THROW(read_file("/nonexistent-folder/x.npy"), std::runtime_error);
}

}  // namespace
}  // namespace vkg::io
