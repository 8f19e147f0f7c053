// `mpirun -np 2 vkgesture train` on a tiny synthetic speaker, through the command line:
// two ranks of a batch train as one process does with the whole batch, a checkpoint written
// by two ranks resumes in one, a batch that does not split is refused, and a rank killed
// mid-run ends the job within seconds leaving a loadable checkpoint.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "io/atomic_file.h"
#include "io/safetensors.h"
#include "tests/common/command_in_folder.h"

namespace vkg {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path& dir() {
  static const fs::path d = test::fresh_folder("vkg_mpi");
  return d;
}

using Result = test::CommandResult;

const std::string kMpirun = std::string(MPIRUN) + " --allow-run-as-root --oversubscribe -np ";

Result run(const std::string& command) {
  return test::run_in(dir(), command);
}

Result vkgesture(const std::string& args, int ranks = 1) {
  return run((ranks > 1 ? kMpirun + std::to_string(ranks) + " " : std::string()) +
             VKGESTURE_BINARY + " " + args);
}

// Batch 4 (2 windows a rank) shares its ranks' pipelines with the other suites' --batch 2
// runs, which a cold shader cache then compiles once. lr 1e-8 keeps the weights where they
// started (Adam moves each by about lr a step), so the five steps compare the same computation
// five times over rather than how Adam's sign-like first steps amplify rounding.
const std::string kTrain =
    "train --data speaker --batch 4 --width 16 --lr 1e-8 --validate-every 100 ";

class MpiTraining : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Result r = vkgesture("make-speaker --out speaker --minutes 0.4 --seed 5");
    ASSERT_EQ(r.status, 0) << r.err;
  }
};

std::vector<float> floats(const io::SafeTensors& f, const std::string& name) {
  const auto& t = f.at(name, "checkpoint");
  std::vector<float> v(t.data.size() / 4);
  std::memcpy(v.data(), t.data.data(), t.data.size());
  return v;
}

// The largest |a - b| over the float tensors named `prefix`*, relative to each tensor's largest
// |a| (at least `floor`: a bias that starts at zero is judged on the weights' scale), and the
// tensor where it is.
std::pair<double, std::string> worst(const fs::path& a, const fs::path& b,
                                     const std::string& prefix, double floor = 0) {
  const io::SafeTensors fa = io::read_safetensors(a), fb = io::read_safetensors(b);
  std::pair<double, std::string> w{0, ""};
  for (const io::SafeTensor& tensor : fa.tensors) {
    const std::string& name = tensor.name;
    if (tensor.dtype != "F32" || name.rfind(prefix, 0) != 0) continue;
    const std::vector<float> x = floats(fa, name), y = floats(fb, name);
    double scale = 0, diff = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      scale = std::max(scale, double(std::abs(x[i])));
      diff = std::max(diff, std::abs(double(x[i]) - y[i]));
    }
    scale = std::max(scale, floor);
    const double relative = scale > 0 ? diff / scale : diff;
    if (relative > w.first) w = {relative, name};
  }
  return w;
}

TEST_F(MpiTraining, TwoRanksOfABatchTrainAsOneProcess) {
  Result one = vkgesture(kTrain + "--steps 5 --out one.safetensors");
  ASSERT_EQ(one.status, 0) << one.err;
  Result two = vkgesture(kTrain + "--steps 5 --out two.safetensors", 2);
  ASSERT_EQ(two.status, 0) << two.err;
  // Rank 0 alone speaks: one summary, with the communication time.
  EXPECT_THAT(two.out, HasSubstr("over 2 ranks (2 windows each): allreduce"));
  std::istringstream lines(two.out);
  int summaries = 0;
  for (std::string line; std::getline(lines, line);)
    summaries += line.find("two.safetensors: 5 steps") != std::string::npos;
  EXPECT_EQ(summaries, 1) << two.out;
  // Weights, BatchNorm's running statistics (every rank's windows), the discriminator's
  // Adam moments and the generator's decoders' ones agree to float rounding.
  for (const char* prefix : {"audio.", "pose.", "face.", "body.", "hand.", "disc."}) {
    const auto [relative, name] =
        worst(dir() / "one.safetensors", dir() / "two.safetensors", prefix, 1.0);
    EXPECT_LT(relative, 1e-5) << name;
  }
  const auto [d_moment, d_name] =
      worst(dir() / "one.safetensors", dir() / "two.safetensors", "optim.discriminator.m");
  EXPECT_LT(d_moment, 1e-4) << d_name;
  // The generator's moments as a whole: a pre-activation within fp32 rounding of a ReLU's kink,
  // which one process's BatchNorm kernels and the synchronised ones round to different sides,
  // makes the audio encoder's gradients differ by per cents, which no bound on rounding covers.
  // Such ties are common (docs/scaling.md: the speaker's first batch of 8 holds one, 7.5e-2 of
  // a tensor's largest value after one step of the L1 terms alone); dr2_batchnorm_paths_test
  // checks both kernel paths against the reference on a batch without one. This batch of 4
  // has none: 3.9e-5; without synchronisation they differ by 1.2.
  const auto [g_moment, g_name] =
      worst(dir() / "one.safetensors", dir() / "two.safetensors", "optim.generator.m");
  EXPECT_LT(g_moment, 0.1) << g_name;
}

TEST_F(MpiTraining, WithoutSyncBatchNormTheRunningStatisticsAreOneRanks) {
  ASSERT_EQ(vkgesture(kTrain + "--steps 2 --out one2.safetensors").status, 0);
  Result two = vkgesture(kTrain + "--steps 2 --no-sync-bn --out nosync.safetensors", 2);
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_GT(worst(dir() / "one2.safetensors", dir() / "nosync.safetensors", "audio.", 1.0).first,
            1e-3);
}

TEST_F(MpiTraining, ACheckpointOfTwoRanksResumesInOne) {
  ASSERT_EQ(vkgesture(kTrain + "--steps 3 --out straight.safetensors").status, 0);
  Result two = vkgesture(kTrain + "--steps 2 --out resumed.safetensors", 2);
  ASSERT_EQ(two.status, 0) << two.err;
  Result one = vkgesture(kTrain + "--steps 3 --resume --out resumed.safetensors");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_THAT(one.out, HasSubstr("resumed at step 2"));
  const io::SafeTensors f = io::read_safetensors(dir() / "resumed.safetensors");
  EXPECT_EQ(f.metadata.at("vkgesture.step"), "3");
  for (const char* prefix : {"audio.", "disc."})
    EXPECT_LT(
        worst(dir() / "straight.safetensors", dir() / "resumed.safetensors", prefix, 1.0).first,
        1e-5)
        << prefix;
}

TEST_F(MpiTraining, ABatchThatDoesNotSplitIsRefused) {
  Result r =
      vkgesture("train --data speaker --batch 7 --width 16 --steps 1 --out odd.safetensors", 2);
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("--batch 7 does not split over 2 ranks"));
  EXPECT_FALSE(fs::exists(dir() / "odd.safetensors"));
}

// The pid of rank `rank` among `mpirun`'s children.
pid_t rank_pid(pid_t mpirun, int rank) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string pid, comm, state;
    pid_t parent = 0;
    if (!(stat >> pid >> comm >> state >> parent) || parent != mpirun) continue;
    std::ifstream environ(entry.path() / "environ", std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(environ)), std::istreambuf_iterator<char>());
    if (all.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
        std::string::npos)
      return pid_t(std::stoi(name));
  }
  return 0;
}

TEST_F(MpiTraining, AKilledRankEndsTheJobAndLeavesALoadableCheckpoint) {
  const fs::path out = dir() / "killed.safetensors";
  const pid_t mpirun = ::fork();
  ASSERT_GE(mpirun, 0);
  if (mpirun == 0) {
    const std::string line = "cd " + dir().string() + " && exec " + kMpirun + "2 " +
                             VKGESTURE_BINARY + " " + kTrain +
                             "--steps 100000 --checkpoint-every 1 --out killed.safetensors "
                             "> killed.out 2> killed.err";
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::seconds(300);
  while (!fs::exists(out) && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(fs::exists(out)) << io::read_file(dir() / "killed.err");
  const pid_t rank1 = rank_pid(mpirun, 1);
  ASSERT_GT(rank1, 0);
  ::kill(rank1, SIGKILL);
  const auto killed = Clock::now();
  int status = 0;
  pid_t done = 0;
  while ((done = ::waitpid(mpirun, &status, WNOHANG)) == 0 &&
         Clock::now() < killed + std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (done == 0) {
    ::kill(mpirun, SIGKILL);
    ::waitpid(mpirun, &status, 0);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - killed).count();
  EXPECT_NE(done, 0) << "mpirun still ran 60 s after a rank was killed";
  EXPECT_LT(seconds, 30);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0);
  // What the user sees: mpirun names the rank that died.
  EXPECT_THAT(io::read_file(dir() / "killed.err"), HasSubstr("rank 1"))
      << io::read_file(dir() / "killed.err");
  // The checkpoint is whole and continues in one process.
  Result resumed =
      vkgesture(kTrain + "--steps 100000 --minutes 0.01 --out killed.safetensors --resume");
  EXPECT_EQ(resumed.status, 0) << resumed.err;
}

}  // namespace
}  // namespace vkg
