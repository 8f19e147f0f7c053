// SIGINT, SIGTERM and SIGHUP sent to every long command once it is working: the exit status
// says so (128 + N), nothing temporary is left in the output folder, beside the inputs or in
// $TMPDIR, and train's checkpoint is written and resumes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/input_file.h"
#include "io/safetensors.h"
#include "tests/cli/child.h"

namespace vkg {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::Child;
using test::start;
using test::tree;
using test::wait_status;

const fs::path& work() {
  return test::work_folder("vkg_interrupt");
}

int run(const std::vector<std::string>& args) {
  const Child c = start(args, work(), work(), work() / "setup.log");
  const int code = wait_status(c.pid);
  EXPECT_EQ(code, 0) << io::read_file(c.log);
  return code;
}

bool contains_name(const fs::path& root, const std::string& prefix) {
  for (const std::string& p : tree(root))
    if (fs::path(p).filename().string().starts_with(prefix)) return true;
  return false;
}

// The folder the pipeline cache is written to (runtime/pipeline.cpp); other processes write
// it too, so only a temporary file named with the child's process number counts.
fs::path pipeline_cache() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "vkgesture";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "vkgesture";
  return {};
}

struct Case {
  std::string name;
  std::vector<std::string> args;  // run in the case's own folder; inputs are in work()
  // When the command is working: a line of its output, else a file (name prefix) anywhere
  // under the case's folder.
  std::string ready_line, ready_file;
  std::set<std::string> kept;  // what an interrupted run leaves on purpose
  std::function<void(const fs::path& folder, const std::string& log)> check;
};

std::string in(const char* name) {
  return (work() / name).string();
}

std::vector<Case> cases() {
  const std::vector<std::string> small{"--size", "256x256", "--msaa", "1"};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  std::string text;
  for (int i = 0; i < 20; ++i) text += "This sentence is here to make the speech long. ";
  return {
      {"train",
       {"train", "--data", in("speaker"), "--batch", "2", "--width", "16", "--validate-every", "1",
        "--checkpoint-every", "100000", "--steps", "100000", "--out", "t.safetensors"},
       "step ",
       "",
       {"t.safetensors", "t.loss.csv", "t.loss.png"},
       [](const fs::path& folder, const std::string& log) {
         EXPECT_NE(log.find("checkpoint t.safetensors written"), std::string::npos) << log;
         ASSERT_TRUE(fs::exists(folder / "t.safetensors"));
         const io::SafeTensors f = io::read_safetensors(folder / "t.safetensors");
         const long long step = std::atoll(f.metadata.at("vkgesture.step").c_str());
         EXPECT_GE(step, 1);
         // Resumable: the run goes on from its checkpoint.
         const Child c = start({"train", "--data", in("speaker"), "--out", "t.safetensors",
                                "--resume", "--steps", std::to_string(step + 1)},
                               folder, folder, folder.parent_path() / "resume.log");
         EXPECT_EQ(wait_status(c.pid), 0) << io::read_file(c.log);
         EXPECT_EQ(io::read_safetensors(folder / "t.safetensors").metadata.at("vkgesture.step"),
                   std::to_string(step + 1));
       }},
      // Per-frame fitting from scratch: about 20 ms a frame, seconds for the 492 frames.
      {"fit",
       {"fit", "--model", in("body.npz"), "--keypoints", in("keypoints"), "--no-temporal", "--out",
        "f.npz", "--report", "f.csv"},
       "",
       "",
       {},
       {}},
      {"render",
       with({"render", "--model", in("body.npz"), "--motion", in("motion.npz"), "--audio",
             in("speaker/clip_000.wav"), "--out", "r.mp4"},
            small),
       "",
       ".r.mp4.tmp",
       {},
       {}},
      {"speak",
       with({"speak", "--weights", in("w.safetensors"), "--text", text, "--out", "s.mp4",
             "--save-speech", "s.wav", "--save-motion", "s.npz"},
            small),
       "",
       ".s.mp4.tmp",
       {},
       {}},
      // The smallest speaker the demo trains on (3 clips, 1 held out): the training is where
      // it is stopped, and the speaker and fit before it are seconds per case.
      {"demo",
       {"demo", "--quick", "--speaker-minutes", "0.6", "--train-minutes", "0.5", "--width", "16",
        "--out", "demo"},
       "[3] fit",
       "",
       {},
       {}},
      {"make-speaker",
       {"make-speaker", "--out", "speaker", "--minutes", "2", "--seed", "9"},
       "",
       "clip_000.npz",
       {},
       {}},
  };
}

class Interrupt : public ::testing::TestWithParam<std::tuple<std::string, int>> {
 protected:
  // A one-clip speaker, the body model, a model trained for two steps, its motion for the
  // clip and that motion's keypoints.
  static void SetUpTestSuite() {
    run({"make-speaker", "--out", in("speaker"), "--minutes", "0.2", "--seed", "5"});
    run({"make-model", "--out", in("body.npz")});
    run({"train", "--data", in("speaker"), "--batch", "2", "--width", "16", "--steps", "2", "--out",
         in("w.safetensors")});
    run({"generate", "--weights", in("w.safetensors"), "--audio", in("speaker/clip_000.wav"),
         "--out", in("motion.npz")});
    run({"make-keypoints", "--model", in("body.npz"), "--motion", in("motion.npz"), "--out",
         in("keypoints")});
  }
};

TEST_P(Interrupt, ExitsWithTheSignalAndLeavesNothingTemporary) {
  const auto& [name, signal] = GetParam();
  Case c;
  for (const Case& each : cases())
    if (each.name == name) c = each;
  const std::string label = name + "_" + sigabbrev_np(signal);
  const fs::path folder = work() / label, tmp = work() / (label + "_tmp");
  fs::create_directories(folder);
  fs::create_directories(tmp);
  const std::set<std::string> others = {"setup.log", "resume.log", label, label + "_tmp",
                                        label + ".log"};
  const std::set<std::string> inputs_before = tree(work(), others);
  std::set<std::string> cache_before;
  if (fs::is_directory(pipeline_cache())) cache_before = tree(pipeline_cache());

  const Child child = start(c.args, folder, tmp, work() / (label + ".log"));
  bool ready = false;
  for (auto until = std::chrono::steady_clock::now() + 120s;
       !ready && std::chrono::steady_clock::now() < until;) {
    std::this_thread::sleep_for(20ms);
    siginfo_t exited{};  // peeked at, not reaped: ended before it was ready
    if (::waitid(P_PID, id_t(child.pid), &exited, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        exited.si_pid == child.pid)
      break;
    if (!c.ready_line.empty())
      ready = io::read_file(child.log).find(c.ready_line) != std::string::npos;
    else if (!c.ready_file.empty())
      ready = contains_name(folder, c.ready_file);
    else  // nothing to see from outside: a second of CPU time is well into the work
      ready = [&] {
        std::ifstream stat("/proc/" + std::to_string(child.pid) + "/stat");
        std::string line;
        std::getline(stat, line);
        std::istringstream fields(line.substr(line.rfind(')') + 2));
        std::vector<std::string> f{std::istream_iterator<std::string>(fields), {}};
        return f.size() > 12 &&
               double(std::stoll(f[11]) + std::stoll(f[12])) / double(sysconf(_SC_CLK_TCK)) >= 1;
      }();
  }
  ::kill(child.pid, signal);
  const int code = wait_status(child.pid);
  const std::string log = io::read_file(child.log);
  ASSERT_TRUE(ready) << name << " never got to work: " << log;
  EXPECT_EQ(code, 128 + signal) << log;

  std::set<std::string> left = tree(folder);
  for (const std::string& k : c.kept) EXPECT_EQ(left.erase(k), 1u) << k << " was not kept";
  for (const std::string& p : left) ADD_FAILURE() << "left in the output folder: " << p;
  for (const std::string& p : tree(tmp)) ADD_FAILURE() << "left in $TMPDIR: " << p;
  for (const std::string& p : tree(work(), others))
    if (!inputs_before.count(p)) ADD_FAILURE() << "left beside the inputs: " << p;
  const std::string ours = ".tmp-" + std::to_string(child.pid) + "-";
  if (fs::is_directory(pipeline_cache()))
    for (const std::string& p : tree(pipeline_cache()))
      if (!cache_before.count(p) && p.find(ours) != std::string::npos)
        ADD_FAILURE() << "left in the pipeline cache: " << p;
  if (c.check) c.check(folder, log);
}

INSTANTIATE_TEST_SUITE_P(EveryLongCommand, Interrupt,
                         ::testing::Combine(::testing::Values("train", "fit", "render", "speak",
                                                              "demo", "make-speaker"),
                                            ::testing::Values(SIGINT, SIGTERM, SIGHUP)),
                         [](const auto& info) {
                           std::string name = std::get<0>(info.param) + "_" +
                                              sigabbrev_np(std::get<1>(info.param));
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace vkg
