// The private scratch folder (fresh, 0700, removed on the way out) and the folder of outputs
// that appears whole (io/scratch_folder.h, io/atomic_folder.h).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_folder.h"
#include "io/error.h"
#include "io/input_file.h"
#include "io/remove_on_signal.h"
#include "io/scratch_folder.h"

namespace vkg::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  static const fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("vkg_io_folders_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

TEST(ScratchFolder, IsFreshPrivateAndRemoved) {
  fs::path first, second;
  {
    ScratchFolder a("vkg-test-"), b("vkg-test-");
    first = a.path();
    second = b.path();
    EXPECT_NE(first, second);
    struct stat info {};
    ASSERT_EQ(::lstat(first.c_str(), &info), 0);
    EXPECT_TRUE(S_ISDIR(info.st_mode));  // made here, not a link someone planted
    EXPECT_EQ(info.st_mode & 0777, 0700u);
    std::ofstream(first / "speech.wav") << "x";
  }
  EXPECT_FALSE(fs::exists(first));
  EXPECT_FALSE(fs::exists(second));
}

TEST(AtomicFolder, AppearsWholeOrNotAtAll) {
  const fs::path parent = scratch() / "whole", out = parent / "kp";
  {
    AtomicFolder folder(out);
    std::ofstream(folder.temp_path() / "frame_0.json") << "{}";
    EXPECT_FALSE(fs::exists(out));  // nothing under the final name while it is written
  }
  EXPECT_FALSE(fs::exists(out));  // abandoned: removed, temporary folder and all
  EXPECT_TRUE(fs::is_empty(parent));
  {
    AtomicFolder folder(out.string() + "/");
    std::ofstream(folder.temp_path() / "frame_0.json") << "{}";
    folder.commit();
  }
  EXPECT_EQ(read_file(out / "frame_0.json"), "{}");
  // Into a folder that holds other files: they stay, ours replace their namesakes.
  std::ofstream(out / "notes.txt") << "mine";
  {
    AtomicFolder folder(out);
    std::ofstream(folder.temp_path() / "frame_0.json") << "[]";
    folder.commit();
  }
  EXPECT_EQ(read_file(out / "frame_0.json"), "[]");
  EXPECT_EQ(read_file(out / "notes.txt"), "mine");
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(parent)) entries += e.path() == out ? 0 : 1;
  EXPECT_EQ(entries, 0u) << "a temporary folder was left beside it";
}

TEST(AtomicFolder, NeverReplacesAFile) {
  const fs::path file = scratch() / "a_file";
  std::ofstream(file) << "keep";
  EXPECT_THROW(AtomicFolder{file}, InputError);
  EXPECT_EQ(read_file(file), "keep");
}

// The demo fills a folder of folders; a signal cleanup that removed only a flat folder's
// files would leave an interrupted demo's whole temporary tree beside the destination.
TEST(AtomicFolder, ASignalRemovesTheWholeTreeButNothingALinkNames) {
  const fs::path parent = scratch() / "signalled", outside = scratch() / "outside";
  fs::create_directories(parent);
  fs::create_directories(outside);
  std::ofstream(outside / "keep.txt") << "keep";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    install_signal_cleanup();
    AtomicFolder folder(parent / "demo");
    const fs::path deep = folder.temp_path() / "data" / "keypoints" / "clip_000";
    fs::create_directories(deep);
    std::ofstream(deep / "frame_0.json") << "{}";
    std::ofstream(folder.temp_path() / "report.md") << "#";
    fs::create_directory_symlink(outside, folder.temp_path() / "data" / "link");
    ::raise(SIGTERM);
    ::_exit(0);  // not reached: the signal ends the process
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(parent)) left.push_back(e.path().string());
  EXPECT_TRUE(left.empty()) << left.front();
  EXPECT_EQ(read_file(outside / "keep.txt"), "keep");
}

}  // namespace
}  // namespace vkg::io
