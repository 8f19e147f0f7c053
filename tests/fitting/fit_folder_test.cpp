// The keypoint-folder workflow that `fit` and the demo share, and the accuracy figures the demo
// reports: a folder fits to what the fitter gives frame by frame, an empty one is refused by
// name; the alignment recovers a planted similarity and the joint error a planted offset.
#include "fitting/fit_folder.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "body/lbs_joints.h"
#include "fitting/accuracy.h"
#include "fitting/synthetic_keypoints.h"
#include "io/error.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::fitting {
namespace {

namespace fs = std::filesystem;
using testing_support::procedural_model;

const Camera kCamera{5000, 1080, 1080};

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("fit_folder_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(FitKeypointFolder, IsTheFitterFrameByFrameSmoothed) {
  const body::Model& m = procedural_model();
  const body::Motion truth = speaking_motion(m, 12, 5);
  const auto detections = synthetic_keypoints(m, truth, kCamera, {.noise_px = 1.0, .seed = 2});
  const fs::path dir = scratch("frames");
  for (size_t t = 0; t < detections.size(); ++t)
    write_keypoint_file(keypoint_file_name(dir, "clip", (long long)t), {detections[t]});

  FolderFitOptions options;
  options.fit.camera = kCamera;
  options.smoothing = {.window = 7, .order = 2};  // within the 12 frames
  size_t calls = 0;
  options.on_frame = [&](size_t done, size_t total, const FrameFit&) {
    EXPECT_EQ(done, ++calls);
    EXPECT_EQ(total, detections.size());
  };
  const FolderFit fit = fit_keypoint_folder(m, dir, options);
  EXPECT_EQ(calls, detections.size());
  ASSERT_EQ(fit.frames.size(), detections.size());
  ASSERT_EQ(fit.fits.size(), detections.size());

  VideoFitter fitter(m, options.fit);
  std::vector<FrameFit> by_hand;
  for (const auto& person : track_person(read_keypoint_folder(dir), -1))
    by_hand.push_back(fitter.fit(person));
  const body::Motion expected =
      smooth_motion(to_motion(m, by_hand, options.frame_rate), options.smoothing);
  EXPECT_EQ(fit.motion.frames, expected.frames);
  EXPECT_EQ(fit.motion.poses, expected.poses);
  EXPECT_EQ(fit.motion.translation, expected.translation);
  EXPECT_NE(fit.motion.poses, to_motion(m, by_hand, options.frame_rate).poses);  // smoothed
}

TEST(FitKeypointFolder, AFolderWithNoPersonIsRefusedByName) {
  const fs::path dir = scratch("nobody");
  for (long long t = 0; t < 3; ++t) write_keypoint_file(keypoint_file_name(dir, "clip", t), {});
  try {
    fit_keypoint_folder(procedural_model(), dir, {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + ": no person in any of its 3 frames"),
              std::string::npos)
        << e.what();
  }
}

TEST(FitAccuracy, ProcrustesUndoesAPlantedSimilarity) {
  const Eigen::Matrix3Xd target = Eigen::Matrix3Xd::Random(3, 22);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  const Eigen::Matrix3Xd moved =
      ((1.7 * rotation * target).colwise() + Eigen::Vector3d(0.3, -2, 5)).eval();
  EXPECT_LT((procrustes(moved, target) - target).cwiseAbs().maxCoeff(), 1e-12);
  // A reflection is not a rotation: it is not undone.
  Eigen::Matrix3Xd mirrored = target;
  mirrored.row(0) *= -1;
  EXPECT_GT((procrustes(mirrored, target) - target).cwiseAbs().maxCoeff(), 0.1);
}

TEST(FitAccuracy, JointErrorMeasuresAPlantedOffsetWhichTheAlignmentTakesOut) {
  const body::Model& m = procedural_model();
  const body::Motion truth = speaking_motion(m, 4, 7);
  const body::JointSubset subset = body::joint_subset(m);
  std::vector<FrameFit> fits(size_t(truth.frames));
  for (int t = 0; t < truth.frames; ++t) {
    fits[size_t(t)].joints = body::posed_joints(m, subset, truth.frame(m, t));
    for (size_t j = 0; j < fits[size_t(t)].joints.size(); j += 3) fits[size_t(t)].joints[j] += 0.01;
  }
  const JointError e = body_joint_error(m, fits, truth);
  EXPECT_EQ(e.joints, 22 * truth.frames);
  EXPECT_NEAR(e.mean_mm(), 10.0, 1e-9);
  EXPECT_NEAR(e.aligned_mean_mm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace vkg::fitting
