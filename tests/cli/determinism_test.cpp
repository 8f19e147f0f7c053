// train, generate, render, fit and speak end to end give the same bytes run to run and
// whatever LP_NUM_THREADS lavapipe runs with: no float atomics, no reduction whose order
// follows the threads (docs/design.md, "Runtime rules"), and nothing else that does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/input_file.h"
#include "tests/cli/child.h"

namespace vkg {
namespace {

namespace fs = std::filesystem;

const fs::path& work() {
  return test::work_folder("vkg_determinism");
}

std::string in(const char* name) {
  return (work() / name).string();
}

void run(const std::vector<std::string>& args, const fs::path& cwd, const std::string& threads) {
  const test::Child c =
      test::start(args, cwd, work() / "tmp", work() / "run.log", {"LP_NUM_THREADS=" + threads});
  ASSERT_EQ(test::wait_status(c.pid), 0) << io::read_file(c.log);
}

// Every output of the pipeline from the shared inputs, made in a folder of its own.
std::map<std::string, std::string> pipeline(const std::string& label, const std::string& threads) {
  const fs::path folder = work() / label;
  fs::create_directories(folder);
  const std::vector<std::vector<std::string>> steps = {
      {"train", "--data", in("speaker"), "--batch", "2", "--width", "16", "--steps", "3",
       "--validate-every", "3", "--out", "w.safetensors"},
      {"generate", "--weights", "w.safetensors", "--audio", in("speaker/clip_000.wav"), "--seed",
       "2", "--out", "g.npz"},
      {"render", "--model", in("body.npz"), "--motion", "g.npz", "--audio",
       in("speaker/clip_000.wav"), "--out", "r.mp4", "--size", "64x64", "--msaa", "4", "--fps",
       "10"},
      {"fit", "--model", in("body.npz"), "--keypoints", in("keypoints"), "--out", "f.npz"},
      {"speak", "--weights", "w.safetensors", "--audio", in("speaker/clip_000.wav"), "--out",
       "s.mp4", "--size", "64x64", "--msaa", "1", "--fps", "10", "--save-motion", "s.npz"},
  };
  for (const auto& args : steps) {
    run(args, folder, threads);
    if (::testing::Test::HasFatalFailure()) return {};
  }
  std::map<std::string, std::string> bytes;
  // Not the loss log: it holds the windows per second, a time.
  for (const char* file : {"w.safetensors", "g.npz", "r.mp4", "f.npz", "s.mp4", "s.npz"})
    bytes[file] = io::read_file(folder / file);
  return bytes;
}

TEST(Determinism, TheWholePipelineRepeatsByteForByteAcrossThreadCounts) {
  run({"make-speaker", "--out", in("speaker"), "--minutes", "0.2", "--seed", "5"}, work(), "1");
  run({"make-model", "--out", in("body.npz")}, work(), "1");
  run({"make-keypoints", "--model", in("body.npz"), "--motion", in("speaker/clip_000.npz"), "--out",
       in("keypoints")},
      work(), "1");
  ASSERT_FALSE(HasFatalFailure());
  const auto one = pipeline("threads_1", "1");
  const auto four = pipeline("threads_4", "4");
  const auto again = pipeline("threads_4_again", "4");
  ASSERT_FALSE(HasFatalFailure());
  for (const auto& [file, bytes] : one) {
    EXPECT_GT(bytes.size(), 0u) << file;
    EXPECT_TRUE(four.at(file) == bytes) << file << " differs between 1 and 4 threads";
    EXPECT_TRUE(again.at(file) == four.at(file)) << file << " differs run to run";
  }
}

}  // namespace
}  // namespace vkg
