// The fitter on scripted speaking motions through synthetic keypoints: accuracy (reprojection,
// Procrustes-aligned 3D joints), the seed's held shape and orientation, temporal against
// per-frame fitting on dropouts and glitches, foot contact on a standing clip, and the
// posture option on a seated one whose legs are out of view.
#include "fitting/fitter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <numbers>

#include "body/lbs_joints.h"
#include "fitting/synthetic_keypoints.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::fitting {
namespace {

using testing_support::procedural_model;

constexpr int kFrames = 60;
const Camera kCamera{5000, 1080, 1080};
// Pelvis, spine, neck, collars, head, shoulders, elbows, wrists.
constexpr std::array<int, 13> kUpperBody = {0, 3, 6, 9, 12, 13, 14, 15, 16, 17, 18, 19, 20};

struct FitRun {
  std::vector<FrameFit> fits;
  std::vector<PersonKeypoints> clean;      // the truth's keypoints without noise
  std::vector<std::vector<double>> truth;  // 127 x 3 per frame
  double seconds = 0;
};

FitRun fit_run(const body::Motion& motion, const KeypointNoise& noise, FitOptions options) {
  const body::Model& m = procedural_model();
  options.camera = kCamera;
  const auto keypoints = synthetic_keypoints(m, motion, kCamera, noise);
  KeypointNoise none;
  none.seed = noise.seed;
  VideoFitter fitter(m, options);
  FitRun r;
  r.clean = synthetic_keypoints(m, motion, kCamera, none);
  const body::JointSubset subset = body::joint_subset(m);
  for (int t = 0; t < motion.frames; ++t) {
    r.fits.push_back(fitter.fit(keypoints[t]));
    r.seconds += r.fits.back().seconds;
    r.truth.push_back(body::posed_joints(m, subset, motion.frame(m, t)));
  }
  return r;
}

// Mean joint distance (metres) after the similarity transform that best maps fit onto truth.
double procrustes_error(const std::vector<double>& fit, const std::vector<double>& truth) {
  const int n = int(kUpperBody.size());
  Eigen::Matrix3Xd a(3, n), b(3, n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      a(c, i) = fit[3 * kUpperBody[i] + c];
      b(c, i) = truth[3 * kUpperBody[i] + c];
    }
  const Eigen::Matrix4d T = Eigen::umeyama(a, b, true);
  const Eigen::Matrix3Xd aligned =
      (T.topLeftCorner<3, 3>() * a).colwise() + T.topRightCorner<3, 1>();
  return (aligned - b).colwise().norm().mean();
}

double mean_procrustes(const FitRun& r) {
  double sum = 0;
  for (size_t t = 0; t < r.fits.size(); ++t) sum += procrustes_error(r.fits[t].joints, r.truth[t]);
  return sum / double(r.fits.size());
}

// Mean second difference of the 55 kinematic joints per frame (metres).
double jitter(const std::vector<std::vector<double>>& joints) {
  double sum = 0;
  int count = 0;
  for (size_t t = 1; t + 1 < joints.size(); ++t)
    for (int j = 0; j < body::kJoints; ++j) {
      double a2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double a =
            joints[t + 1][3 * j + c] - 2 * joints[t][3 * j + c] + joints[t - 1][3 * j + c];
        a2 += a * a;
      }
      sum += std::sqrt(a2);
      ++count;
    }
  return sum / count;
}

std::vector<std::vector<double>> fitted_joints(const FitRun& r) {
  std::vector<std::vector<double>> j;
  for (const auto& f : r.fits) j.push_back(f.joints);
  return j;
}

double median_reprojection(const FitRun& r) {
  std::vector<double> medians;
  for (const auto& f : r.fits) medians.push_back(f.reprojection.median);
  std::sort(medians.begin(), medians.end());
  return medians[medians.size() / 2];
}

// Median over frames of the per-frame median distance to the noise-free keypoints.
double median_true_reprojection(const FitRun& r) {
  std::vector<double> medians;
  for (size_t t = 0; t < r.fits.size(); ++t)
    medians.push_back(
        summarize(reprojection_distances(r.fits[t].joints, r.clean[t], kCamera)).median);
  std::sort(medians.begin(), medians.end());
  return medians[medians.size() / 2];
}

void report(const char* name, const FitRun& r) {
  std::printf(
      "%-28s reprojection median %.2f px, upper body %.1f mm, jitter %.2f mm "
      "(truth %.2f), %.1f ms/frame after the first, first %.0f ms\n",
      name, median_reprojection(r), 1e3 * mean_procrustes(r), 1e3 * jitter(fitted_joints(r)),
      1e3 * jitter(r.truth), 1e3 * (r.seconds - r.fits[0].seconds) / double(r.fits.size() - 1),
      1e3 * r.fits[0].seconds);
}

TEST(Fitter, CleanSpeakingMotion) {
  const body::Motion motion = speaking_motion(procedural_model(), kFrames, 11);
  const FitRun r = fit_run(motion, {.noise_px = 2.0, .seed = 2}, {});
  report("temporal, 2 px noise", r);
  EXPECT_LE(median_reprojection(r), 3.0);
  EXPECT_LE(mean_procrustes(r), 0.020);
  for (const auto& f : r.fits) {
    EXPECT_TRUE(f.fitted);
    EXPECT_EQ(f.variables.betas, r.fits[0].variables.betas);
    EXPECT_EQ(f.variables.global_orient, r.fits[0].variables.global_orient);
  }
}

// Mean horizontal (x, z: the camera is level) speed of the toe and heel joints, metres per frame.
double foot_sliding(const std::vector<std::vector<double>>& joints) {
  double sum = 0;
  int count = 0;
  for (size_t t = 1; t < joints.size(); ++t)
    for (int j = 60; j <= 65; ++j) {
      sum += std::hypot(joints[t][3 * j] - joints[t - 1][3 * j],
                        joints[t][3 * j + 2] - joints[t - 1][3 * j + 2]);
      ++count;
    }
  return sum / count;
}

TEST(Fitter, TemporalBeatsPerFrameOnDropoutsAndGlitches) {
  const body::Motion motion = speaking_motion(procedural_model(), kFrames, 12);
  const KeypointNoise noise{.noise_px = 2.0, .dropout = 0.05, .glitch = 0.05, .seed = 12};
  const FitRun temporal = fit_run(motion, noise, {.feet = false});
  const FitRun per_frame = fit_run(motion, noise, {.temporal = false, .feet = false});
  report("temporal, dropout+glitch", temporal);
  report("--no-temporal, dropout+glitch", per_frame);
  EXPECT_LT(mean_procrustes(temporal), 0.85 * mean_procrustes(per_frame));
  EXPECT_LT(jitter(fitted_joints(temporal)), 0.5 * jitter(fitted_joints(per_frame)));
}

TEST(Fitter, FootContactKeepsPlantedFeetStill) {
  const body::Motion motion = speaking_motion(procedural_model(), kFrames, 13);
  const KeypointNoise noise{.noise_px = 2.0, .seed = 4};
  const FitRun feet = fit_run(motion, noise, {.feet = true});
  const FitRun free = fit_run(motion, noise, {.feet = false});
  const double slide_on = foot_sliding(fitted_joints(feet)),
               slide_off = foot_sliding(fitted_joints(free));
  std::printf(
      "foot sliding: truth %.2f mm/frame, --feet %.2f, without %.2f; reprojection median "
      "%.2f vs %.2f px (to the noisy keypoints), %.2f vs %.2f px (to the true ones)\n",
      1e3 * foot_sliding(feet.truth), 1e3 * slide_on, 1e3 * slide_off, median_reprojection(feet),
      median_reprojection(free), median_true_reprojection(feet), median_true_reprojection(free));
  int planted = 0;
  for (const auto& f : feet.fits) planted += f.planted[0] + f.planted[1];
  EXPECT_GT(planted, kFrames);  // both feet, most frames
  EXPECT_LT(slide_on, 0.5 * slide_off);
  // Pinned feet stop following the keypoint noise, so the fit sits a little farther from the
  // noisy points and no farther from the true ones.
  EXPECT_LE(median_true_reprojection(feet), median_true_reprojection(free) + 0.05);
  EXPECT_LE(median_reprojection(feet), median_reprojection(free) + 0.25);
}

TEST(Fitter, FootContactDoesNotPinFeetThatMove) {
  // The whole body sways a few centimetres, feet included (slowly enough that a 5-frame window
  // sometimes calls them still): the contact terms must not hold them away from the keypoints.
  const body::Motion motion = speaking_motion(procedural_model(), kFrames, 13, 9.0, true);
  const KeypointNoise noise{.noise_px = 2.0, .seed = 4};
  const FitRun feet = fit_run(motion, noise, {.feet = true});
  const FitRun free = fit_run(motion, noise, {.feet = false});
  const double truth = foot_sliding(feet.truth);
  std::printf(
      "swaying feet: truth %.2f mm/frame, --feet %.2f, without %.2f; reprojection to the "
      "true points %.2f vs %.2f px\n",
      1e3 * truth, 1e3 * foot_sliding(fitted_joints(feet)), 1e3 * foot_sliding(fitted_joints(free)),
      median_true_reprojection(feet), median_true_reprojection(free));
  EXPECT_GT(truth, 0.002);
  EXPECT_LT(std::abs(foot_sliding(fitted_joints(feet)) - truth),
            std::abs(foot_sliding(fitted_joints(free)) - truth));
  EXPECT_LE(median_true_reprojection(feet), median_true_reprojection(free) + 0.05);
}

// The synthetic speaker's seated legs (speaker/gesture_rules.cpp): hips R_z(+-0.08) R_x(-1.5),
// knees 1.5 rad about x, on a scripted upper body.
body::Motion seated(body::Motion m) {
  for (int t = 0; t < m.frames; ++t) {
    double* pose = m.poses.data() + size_t(t) * body::kFullPose;
    for (int side = 0; side < 2; ++side) {
      const Eigen::AngleAxisd hip(
          Eigen::AngleAxisd(side == 0 ? 0.08 : -0.08, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-1.5, Eigen::Vector3d::UnitX()));
      const Eigen::Vector3d v = hip.angle() * hip.axis();
      for (int c = 0; c < 3; ++c) {
        pose[3 * (1 + side) + c] = v[c];
        pose[3 * (4 + side) + c] = c == 0 ? 1.5 : 0.0;
      }
    }
  }
  return m;
}

Eigen::Matrix3d rotation(const double* axis_angle) {
  const Eigen::Vector3d v(axis_angle[0], axis_angle[1], axis_angle[2]);
  return v.norm() < 1e-12 ? Eigen::Matrix3d::Identity()
                          : Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
}

// The largest angle (radians) between the fitted and the true rotation of the hips and knees
// (joints 1, 2, 4, 5) over the frames.
double leg_error(const std::vector<FrameFit>& fits, const body::Motion& truth) {
  double worst = 0;
  for (size_t t = 0; t < fits.size(); ++t)
    for (int j : {1, 2, 4, 5}) {
      const Eigen::Matrix3d fit = rotation(fits[t].variables.body_pose.data() + 3 * (j - 1));
      const Eigen::Matrix3d real = rotation(truth.poses.data() + t * body::kFullPose + 3 * j);
      worst = std::max(worst, Eigen::AngleAxisd(fit.transpose() * real).angle());
    }
  return worst;
}

// A speaker framed from the hips up: the keypoints show nothing of the legs (knees, ankles,
// feet; the demo's 1080 x 1080, f = 5000 camera leaves them outside the image), so the fitted
// legs are the prior's and follow FitOptions::posture.
TEST(Fitter, UnseenLegsKeepTheSeatedPosture) {
  const body::Model& m = procedural_model();
  const body::Motion motion = seated(speaking_motion(m, 20, 15));
  auto keypoints = synthetic_keypoints(m, motion, kCamera, {.noise_px = 2.0, .seed = 7});
  for (auto& k : keypoints)
    for (int i : {10, 11, 13, 14, 19, 20, 21, 22, 23, 24})
      for (int c = 0; c < 3; ++c) k.body[3 * i + c] = 0;
  auto fit_all = [&](Posture posture) {
    VideoFitter fitter(m, {.camera = kCamera, .posture = posture});
    std::vector<FrameFit> fits;
    for (const auto& k : keypoints) fits.push_back(fitter.fit(k));
    return fits;
  };
  const std::vector<FrameFit> sitting = fit_all(Posture::Seated);
  const std::vector<FrameFit> standing = fit_all(Posture::Standing);
  const double degrees = 180 / std::numbers::pi;
  std::printf("unseen seated legs: worst hip/knee error %.1f degrees seated, %.1f standing\n",
              degrees * leg_error(sitting, motion), degrees * leg_error(standing, motion));
  EXPECT_LT(degrees * leg_error(sitting, motion), 3.0);
  for (const FrameFit& f : standing)  // the default keeps its straight legs
    for (int knee : {9, 12}) EXPECT_LT(std::abs(f.variables.body_pose[knee]), 0.2);
}

TEST(Fitter, FramesWithoutPeopleNeitherCrashNorPlaceTheCamera) {
  const body::Model& m = procedural_model();
  const body::Motion motion = speaking_motion(m, 6, 14);
  auto keypoints = synthetic_keypoints(m, motion, kCamera, {.noise_px = 1.0, .seed = 6});
  keypoints[0] = PersonKeypoints{};  // nobody yet
  keypoints[3] = PersonKeypoints{};  // lost for a frame
  for (bool temporal : {true, false}) {
    VideoFitter fitter(m, {.camera = kCamera, .temporal = temporal});
    std::vector<FrameFit> fits;
    for (const auto& k : keypoints) fits.push_back(fitter.fit(k));
    EXPECT_FALSE(fits[0].fitted);
    EXPECT_EQ(fits[0].reprojection.points, 0);
    EXPECT_TRUE(fits[1].fitted);
    EXPECT_TRUE(fits[3].fitted);
    EXPECT_LT(fits[5].reprojection.median, 3.0);
    // The file's shape is the first fitted frame's; hands are written with the mean added.
    const body::Motion out = to_motion(m, fits);
    EXPECT_EQ(out.frames, 6);
    EXPECT_EQ(out.betas, fits[1].variables.betas);
    const auto hand =
        body::hand_pose_from_pca<double>(m, body::Side::Left, fits[4].variables.left_hand, false);
    for (int i = 0; i < body::kHandPose; ++i)
      EXPECT_DOUBLE_EQ(out.poses[4 * body::kFullPose + 75 + i], hand[i]);
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(out.translation[3 * 4 + c], fits[4].variables.translation[c]);
  }
}

}  // namespace
}  // namespace vkg::fitting
