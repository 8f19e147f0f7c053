// Faults while a command works: the GPU lost at a queue submission or out of memory at an
// allocation (VKG_FAULT, runtime/fault.h) during a resumed training, a render and a generation,
// and an output folder gone by the time train writes its plot. Each exits non-zero with one
// line naming what failed, leaves what was there byte for byte (train's previous checkpoint,
// loss log and plot) and no partial output or temporary file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "io/input_file.h"
#include "tests/cli/child.h"

namespace vkg {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path& work() {
  return test::work_folder("vkg_fault");
}

std::string in(const char* name) {
  return (work() / name).string();
}

struct Outcome {
  int code = -1;
  std::string log;
};

Outcome run(const std::vector<std::string>& args, const fs::path& cwd,
            const std::vector<std::string>& env = {}) {
  const test::Child c = test::start(args, cwd, cwd / "tmp", work() / "run.log", env);
  const int code = test::wait_status(c.pid);
  return {code, io::read_file(c.log)};
}

// Exactly one error line, the last, naming `what`.
void expect_one_error(const std::string& log, const std::string& what) {
  const size_t at = log.find("error: ");
  ASSERT_NE(at, std::string::npos) << log;
  EXPECT_EQ(log.find("error: ", at + 1), std::string::npos) << log;
  EXPECT_EQ(log.find('\n', at), log.size() - 1) << log;
  EXPECT_NE(log.find(what, at), std::string::npos) << log;
}

std::map<std::string, std::string> contents(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const std::string& p : test::tree(folder))
    files[p] = fs::is_regular_file(folder / p) ? io::read_file(folder / p) : "(folder)";
  return files;
}

// A folder per case, with its $TMPDIR inside.
fs::path case_folder(const std::string& name) {
  const fs::path folder = work() / name;
  fs::create_directories(folder / "tmp");
  return folder;
}

class Fault : public ::testing::Test {
 protected:
  // A one-clip speaker, the body model, a three-step run and its motion for the clip.
  static void SetUpTestSuite() {
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"make-speaker", "--out", in("speaker"), "--minutes", "0.2", "--seed", "5"},
             {"make-model", "--out", in("body.npz")},
             {"train", "--data", in("speaker"), "--batch", "2", "--width", "16", "--steps", "3",
              "--out", in("w.safetensors")},
             {"generate", "--weights", in("w.safetensors"), "--audio", in("speaker/clip_000.wav"),
              "--out", in("motion.npz")}}) {
      const Outcome o = run(args, work());
      ASSERT_EQ(o.code, 0) << o.log;
    }
  }
};

const std::vector<std::string> kTrain = {"--batch", "2", "--width", "16", "--validate-every", "3"};

// A resumed run that fails leaves the checkpoint, log and plot it resumed from as they were.
TEST_F(Fault, InTrainingThePreviousCheckpointStaysIntact) {
  struct Case {
    std::string fault, what;
    bool during_steps;  // else while the trainer is made
  };
  const fs::path base = case_folder("train_base");
  std::vector<std::string> first{"train", "--data", in("speaker"),  "--steps",
                                 "3",     "--out",  "c.safetensors"};
  first.insert(first.end(), kTrain.begin(), kTrain.end());
  ASSERT_EQ(run(first, base).code, 0);
  // The 40th submission is a few dozen steps in; the trainer makes about 18 allocations.
  for (const Case& c : {Case{"device-lost@1", "VK_ERROR_DEVICE_LOST", true},
                        Case{"device-lost@40", "VK_ERROR_DEVICE_LOST", true},
                        Case{"alloc@1", "VK_ERROR_OUT_OF_DEVICE_MEMORY", false},
                        Case{"alloc@12", "VK_ERROR_OUT_OF_DEVICE_MEMORY", false}}) {
    SCOPED_TRACE(c.fault);
    const fs::path folder = case_folder("train_" + c.fault);
    for (const char* file : {"c.safetensors", "c.loss.csv", "c.loss.png"})
      fs::copy_file(base / file, folder / file);
    const auto before = contents(folder);
    ASSERT_TRUE(before.count("c.loss.png"));
    const Outcome o = run(
        {"train", "--data", in("speaker"), "--steps", "100", "--out", "c.safetensors", "--resume"},
        folder, {"VKG_FAULT=" + c.fault});
    EXPECT_EQ(o.code, 1) << o.log;
    expect_one_error(o.log, c.what);
    if (c.during_steps) {
      EXPECT_NE(o.log.find("resumed at step 3"), std::string::npos) << o.log;
      expect_one_error(o.log, "c.safetensors holds the checkpoint of step 3");
    }
    EXPECT_TRUE(contents(folder) == before) << "the files of the run it resumed changed";
  }
}

TEST_F(Fault, InARenderNoVideoIsWritten) {
  for (const std::string fault : {"device-lost@1", "device-lost@100", "alloc@1", "alloc@6"}) {
    SCOPED_TRACE(fault);
    const fs::path folder = case_folder("render_" + fault);
    const Outcome o =
        run({"render", "--model", in("body.npz"), "--motion", in("motion.npz"), "--audio",
             in("speaker/clip_000.wav"), "--out", "r.mp4", "--size", "64x64", "--msaa", "1"},
            folder, {"VKG_FAULT=" + fault});
    EXPECT_EQ(o.code, 1) << o.log;
    expect_one_error(o.log, fault.starts_with("alloc") ? "VK_ERROR_OUT_OF_DEVICE_MEMORY"
                                                       : "VK_ERROR_DEVICE_LOST");
    EXPECT_EQ(test::tree(folder), std::set<std::string>{"tmp"}) << "a partial or temporary file";
  }
}

TEST_F(Fault, InAGenerationNoMotionIsWritten) {
  for (const std::string fault : {"device-lost@1", "device-lost@4", "alloc@1", "alloc@3"}) {
    SCOPED_TRACE(fault);
    const fs::path folder = case_folder("generate_" + fault);
    const Outcome o = run({"generate", "--weights", in("w.safetensors"), "--audio",
                           in("speaker/clip_000.wav"), "--out", "g.npz"},
                          folder, {"VKG_FAULT=" + fault});
    EXPECT_EQ(o.code, 1) << o.log;
    expect_one_error(o.log, fault.starts_with("alloc") ? "VK_ERROR_OUT_OF_DEVICE_MEMORY"
                                                       : "VK_ERROR_DEVICE_LOST");
    EXPECT_EQ(test::tree(folder), std::set<std::string>{"tmp"}) << "a partial or temporary file";
  }
}

TEST_F(Fault, AMisspelledFaultIsAnError) {
  const Outcome o = run({"generate", "--weights", in("w.safetensors"), "--audio",
                         in("speaker/clip_000.wav"), "--out", "g.npz"},
                        case_folder("misspelled"), {"VKG_FAULT=device_lost@1"});
  EXPECT_EQ(o.code, 1) << o.log;
  expect_one_error(o.log, "VKG_FAULT=device_lost@1: expected device-lost@N or alloc@N");
}

// The plot's folder gone by the end of a resumed run: the new log and checkpoint must not be
// written all the same, beside the old plot.
TEST_F(Fault, ThePlotFailingLeavesThePreviousSet) {
  const fs::path folder = case_folder("plot");
  fs::create_directories(folder / "plots");
  std::vector<std::string> first{"train", "--data",        in("speaker"), "--steps",    "3",
                                 "--out", "c.safetensors", "--plot",      "plots/c.png"};
  first.insert(first.end(), kTrain.begin(), kTrain.end());
  ASSERT_EQ(run(first, folder).code, 0);
  const auto before = contents(folder);
  const test::Child c =
      test::start({"train", "--data", in("speaker"), "--steps", "60", "--out", "c.safetensors",
                   "--plot", "plots/c.png", "--resume", "--validate-every", "3"},
                  folder, folder / "tmp", work() / "plot.log");
  // Once it trains, the folder goes (renamed away: its plot is kept for the comparison).
  bool training = false;
  for (auto until = std::chrono::steady_clock::now() + 120s;
       !training && std::chrono::steady_clock::now() < until;) {
    std::this_thread::sleep_for(20ms);
    training = io::read_file(c.log).find("step 6:") != std::string::npos;
  }
  fs::rename(folder / "plots", folder / "plots_moved");
  const int code = test::wait_status(c.pid);
  const std::string log = io::read_file(c.log);
  ASSERT_TRUE(training) << log;
  EXPECT_EQ(code, 1) << log;
  expect_one_error(log, "plots/c.png");
  fs::rename(folder / "plots_moved", folder / "plots");
  EXPECT_TRUE(contents(folder) == before) << "the log or checkpoint changed without the plot";
}

// speak's --save-motion folder gone while the video encodes: the video must not stay without
// the motion asked for beside it.
TEST_F(Fault, ASavedMotionFailingTakesTheVideoWithIt) {
  const fs::path folder = case_folder("speak");
  fs::create_directories(folder / "kept");
  const test::Child c = test::start(
      {"speak", "--weights", in("w.safetensors"), "--audio", in("speaker/clip_000.wav"), "--out",
       "s.mp4", "--save-motion", "kept/s.npz", "--size", "64x64", "--msaa", "1"},
      folder, folder / "tmp", work() / "speak.log");
  bool encoding = false;
  for (auto until = std::chrono::steady_clock::now() + 120s;
       !encoding && std::chrono::steady_clock::now() < until;) {
    std::this_thread::sleep_for(20ms);
    for (const std::string& p : test::tree(folder)) encoding |= p.starts_with(".s.mp4.tmp");
  }
  fs::rename(folder / "kept", folder / "kept_moved");
  const int code = test::wait_status(c.pid);
  const std::string log = io::read_file(c.log);
  ASSERT_TRUE(encoding) << log;
  EXPECT_NE(code, 0) << log;
  expect_one_error(log, "kept/s.npz");
  EXPECT_EQ(test::tree(folder), (std::set<std::string>{"tmp", "kept_moved"}));
}

}  // namespace
}  // namespace vkg
