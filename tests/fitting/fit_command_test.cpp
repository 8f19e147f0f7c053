// `make-keypoints` -> `fit` -> `skin` on the command line: the fitted motion file has the
// documented keys and shapes, and the joints `skin` poses from it project through the camera
// onto the keypoints (trans is the body's translation in camera coordinates).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "fitting/fitter.h"
#include "fitting/openpose.h"
#include "io/npy.h"
#include "io/npz.h"

namespace vkg::fitting {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string command = std::string(VKGESTURE_BINARY) + " " + args + " > /dev/null";
  return std::system(command.c_str());
}

TEST(FitCommand, MakeKeypointsFitSkinRoundTrip) {
  const fs::path dir = fs::temp_directory_path() / ("vkg_fit_cmd_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string d = dir.string();
  ASSERT_EQ(run("make-model --out " + d + "/body.npz"), 0);
  ASSERT_EQ(run("make-keypoints --model " + d + "/body.npz --scripted 20 --out " + d +
                "/kp --width 1280 --height 960 --focal 4000 --noise-px 1 --dropout 0 --glitch 0"),
            0);
  ASSERT_EQ(run("fit --model " + d + "/body.npz --keypoints " + d + "/kp --out " + d +
                "/fit.npz --width 1280 --height 960 --focal 4000 --report " + d + "/fit.csv"),
            0);
  ASSERT_EQ(run("skin --cpu --model " + d + "/body.npz --motion " + d + "/fit.npz --out " + d +
                "/v.npy --joints " + d + "/j.npy"),
            0);

  io::NpzReader npz(dir / "fit.npz");
  EXPECT_EQ(npz.read("poses").shape, (std::vector<size_t>{20, 165}));
  EXPECT_EQ(npz.read("poses").dtype, "<f4");
  EXPECT_EQ(npz.read("trans").shape, (std::vector<size_t>{20, 3}));
  EXPECT_EQ(npz.read("betas").shape, (std::vector<size_t>{10}));
  EXPECT_EQ(npz.read("expressions").shape, (std::vector<size_t>{20, 10}));

  const io::Array joints = io::read_npy(dir / "j.npy");
  ASSERT_EQ(joints.shape, (std::vector<size_t>{20, 127, 3}));
  const std::vector<double> j = io::to_double(joints, "j.npy");
  const auto track = read_keypoints(dir / "kp");
  ASSERT_EQ(track.size(), 20u);
  const Camera camera{4000, 1280, 960};
  for (size_t t = 0; t < track.size(); ++t) {
    const std::vector<double> frame(j.begin() + t * 381, j.begin() + (t + 1) * 381);
    const Reprojection r = summarize(reprojection_distances(frame, track[t], camera));
    EXPECT_GT(r.points, 100);
    EXPECT_LT(r.median, 2.0) << "frame " << t;
  }

  std::ifstream csv(dir / "fit.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.substr(0, 36), "frame,file_number,fitted,points,medi");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 20);
  fs::remove_all(dir);
}

// Frames with nobody in them would fit a default motion and report "0.00 px"; a --report in
// a missing folder would fail after --out was written. Both are refused before any work.
TEST(FitCommand, NothingToFitAndOutputsThatCannotAllBeWrittenAreRefused) {
  const fs::path dir =
      fs::temp_directory_path() / ("vkg_fit_refused_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "empty");
  const std::string d = dir.string();
  ASSERT_EQ(run("make-model --out " + d + "/body.npz"), 0);
  for (int i = 0; i < 3; ++i)
    std::ofstream(dir / "empty" / ("f_00000000000" + std::to_string(i) + "_keypoints.json"))
        << R"({"version":1.3,"people":[]})";
  const std::string fit = "fit --model " + d + "/body.npz --keypoints " + d + "/empty --out " + d +
                          "/m.npz 2> " + d + "/err.txt";
  int status = run(fit);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2);
  std::ifstream err(dir / "err.txt");
  std::string line;
  std::getline(err, line);
  EXPECT_NE(line.find("no person in any of its 3 frames"), std::string::npos) << line;
  EXPECT_FALSE(fs::exists(dir / "m.npz"));

  ASSERT_EQ(run("make-keypoints --model " + d + "/body.npz --scripted 3 --out " + d + "/kp"), 0);
  status = run("fit --model " + d + "/body.npz --keypoints " + d + "/kp --out " + d +
               "/m.npz --report " + d + "/nowhere/r.csv 2> /dev/null");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2);
  EXPECT_FALSE(fs::exists(dir / "m.npz"));
  fs::remove_all(dir);
}

// --scripted has no --motion: the empty input must not fail the output checks with a raw
// "filesystem error: cannot make absolute path".
TEST(FitCommand, ScriptedKeypointsSaveTheirMotion) {
  const fs::path dir = fs::temp_directory_path() / ("vkg_scripted_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string d = dir.string();
  ASSERT_EQ(run("make-model --out " + d + "/body.npz"), 0);
  ASSERT_EQ(run("make-keypoints --model " + d + "/body.npz --scripted 5 --save-motion " + d +
                "/m.npz --out " + d + "/kp"),
            0);
  EXPECT_EQ(io::NpzReader(dir / "m.npz").read("poses").shape, (std::vector<size_t>{5, 165}));
  fs::remove_all(dir);
}

// Mean |second difference| over frames of every skinned joint coordinate, metres per frame^2.
double joint_jitter(const fs::path& joints_npy) {
  const io::Array a = io::read_npy(joints_npy);
  const std::vector<double> j = io::to_double(a, joints_npy.string());
  const size_t frames = a.shape[0], values = a.shape[1] * a.shape[2];
  double sum = 0;
  for (size_t t = 1; t + 1 < frames; ++t)
    for (size_t k = 0; k < values; ++k)
      sum += std::abs(j[(t + 1) * values + k] - 2 * j[t * values + k] + j[(t - 1) * values + k]);
  return sum / double((frames - 2) * values);
}

// --smooth (on by default) takes out the keypoints' frame-to-frame noise that the per-frame
// fits keep; --smooth 0 writes them as they are; a window the filter cannot have is refused.
TEST(FitCommand, SmoothingTakesOutTheKeypointNoise) {
  const fs::path dir = fs::temp_directory_path() / ("vkg_fit_smooth_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string d = dir.string();
  ASSERT_EQ(run("make-model --out " + d + "/body.npz"), 0);
  ASSERT_EQ(run("make-keypoints --model " + d + "/body.npz --scripted 45 --out " + d +
                "/kp --noise-px 3 --dropout 0 --glitch 0 --save-motion " + d + "/truth.npz"),
            0);
  for (const std::string name : {"smooth", "raw"})
    ASSERT_EQ(run("fit --model " + d + "/body.npz --keypoints " + d + "/kp --out " + d + "/" +
                  name + ".npz" + (name == "raw" ? " --smooth 0" : "")),
              0);
  for (const std::string name : {"smooth", "raw", "truth"})
    ASSERT_EQ(run("skin --cpu --model " + d + "/body.npz --motion " + d + "/" + name +
                  ".npz --out " + d + "/v.npy --joints " + d + "/" + name + ".npy"),
              0);
  const double raw = joint_jitter(dir / "raw.npy"), smooth = joint_jitter(dir / "smooth.npy");
  const double truth = joint_jitter(dir / "truth.npy");
  EXPECT_LT(smooth, 0.6 * raw) << "truth " << truth;
  EXPECT_GT(smooth, 0.5 * truth) << "raw " << raw;  // the motion itself is kept

  const int status = run("fit --model " + d + "/body.npz --keypoints " + d + "/kp --out " + d +
                         "/m.npz --smooth 4 2> " + d + "/err.txt");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0);
  std::ifstream err(dir / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("odd window of 5 or more"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "m.npz"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vkg::fitting
