// `vkgesture make-model` + `vkgesture skin` end to end, as a user runs them: the GPU and the
// --cpu reference paths write the same posed vertices and joints, with the documented shapes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "body/motion.h"
#include "io/npy.h"

namespace vkg {
namespace {

std::filesystem::path scratch() {
  auto dir =
      std::filesystem::temp_directory_path() / ("vkg_skin_cmd_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

int run(const std::string& args) {
  std::string command = std::string(VKGESTURE_BINARY) + " " + args + " > /dev/null";
  return std::system(command.c_str());
}

TEST(SkinCommand, GpuAndCpuPathsAgree) {
  auto dir = scratch();
  ASSERT_EQ(run("make-model --out " + (dir / "body.npz").string()), 0);

  body::Motion motion;
  motion.frames = 37;  // more than one GPU batch of 16
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-0.8, 0.8);
  motion.poses.resize(size_t(motion.frames) * 165);
  for (double& v : motion.poses) v = angle(rng);
  motion.translation.resize(size_t(motion.frames) * 3);
  for (double& v : motion.translation) v = 0.1 * angle(rng);
  motion.betas.assign(10, 0.5);
  motion.expressions.resize(size_t(motion.frames) * 10);
  for (double& v : motion.expressions) v = angle(rng);
  body::write_motion(dir / "motion.npz", motion);

  std::string common =
      "skin --model " + (dir / "body.npz").string() + " --motion " + (dir / "motion.npz").string();
  ASSERT_EQ(run(common + " --batch 16 --out " + (dir / "v_gpu.npy").string() + " --joints " +
                (dir / "j_gpu.npy").string()),
            0);
  ASSERT_EQ(run(common + " --cpu --out " + (dir / "v_cpu.npy").string() + " --joints " +
                (dir / "j_cpu.npy").string()),
            0);

  for (auto [gpu, cpu, points] :
       {std::tuple{"v_gpu.npy", "v_cpu.npy", 10475u}, {"j_gpu.npy", "j_cpu.npy", 127u}}) {
    io::Array a = io::read_npy(dir / gpu), b = io::read_npy(dir / cpu);
    EXPECT_EQ(a.dtype, "<f4");
    EXPECT_EQ(a.shape, (std::vector<size_t>{37, points, 3}));
    EXPECT_EQ(b.shape, a.shape);
    std::vector<float> x = io::to_float(a, gpu), y = io::to_float(b, cpu);
    double worst = 0;
    for (size_t i = 0; i < x.size(); i += 3) {
      double length = std::hypot(y[i], y[i + 1], y[i + 2]);
      for (size_t c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(x[i + c] - y[i + c]) / std::max(length, 1e-3));
    }
    EXPECT_LT(worst, 1e-5) << gpu << " vs " << cpu;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vkg
