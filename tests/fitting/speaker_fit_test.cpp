// The fitter on the synthetic speaker (speaker/gesture_rules.cpp) through the demo's keypoints
// (2 px noise, 5 % dropouts, 2 % glitching frames, f = 5000): a seated speaker, upright, its
// forearms held in front of the chest, pointing at the camera, where the image shows least of
// the arms. What the network learns is the fitted motion, so the fit must neither lean the
// speaker nor move the arms more than the speaker does.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>

#include "body/lbs_joints.h"
#include "body/motion.h"
#include "fitting/fitter.h"
#include "fitting/synthetic_keypoints.h"
#include "synthetic/synthetic.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::fitting {
namespace {

using testing_support::procedural_model;

const Camera kCamera{5000, 1080, 1080};
constexpr std::array<int, 4> kArmJoints = {18, 19, 20, 21};  // elbows, wrists

struct SpeakerFit {
  body::Motion truth;
  std::vector<FrameFit> fits;
};

// The first clip of synthetic speaker `seed`, fitted as the demo fits it.
SpeakerFit fit_speaker(uint64_t seed) {
  const body::Model& m = procedural_model();
  synthetic::SpeakerOptions o;
  o.out = testing_support::scratch_dir() / ("fit_speaker_" + std::to_string(seed));
  o.minutes = 0.3;
  o.seed = seed;
  if (!std::filesystem::exists(o.out / "clip_000.npz")) synthetic::make_speaker(o);
  SpeakerFit r;
  r.truth = body::read_motion(o.out / "clip_000.npz", m.num_betas, m.num_expression);
  const auto keypoints = synthetic_keypoints(
      m, r.truth, kCamera, {.noise_px = 2.0, .dropout = 0.05, .glitch = 0.02, .seed = 1});
  VideoFitter fitter(m, {.camera = kCamera, .posture = Posture::Seated});
  for (const PersonKeypoints& k : keypoints) r.fits.push_back(fitter.fit(k));
  return r;
}

// Degrees the body's up axis (SMPL-X +y) leans toward or away from the camera.
double lean_degrees(const double* global_orient) {
  const Eigen::Vector3d v(global_orient[0], global_orient[1], global_orient[2]);
  const Eigen::Vector3d up = Eigen::AngleAxisd(v.norm(), v.normalized()) * Eigen::Vector3d::UnitY();
  return std::asin(up.z()) * 180 / std::numbers::pi;
}

// Mean over frames of sum |x_t - mean x| over the elbows' and wrists' coordinates relative to
// the pelvis (metres): how far the forearms move, whatever the camera depth.
double arm_motion(const std::vector<std::vector<double>>& joints) {
  std::vector<Eigen::Vector3d> mean(kArmJoints.size(), Eigen::Vector3d::Zero());
  auto relative = [&](size_t t, size_t k) {
    const double* j = joints[t].data() + 3 * kArmJoints[k];
    return Eigen::Vector3d(j[0] - joints[t][0], j[1] - joints[t][1], j[2] - joints[t][2]);
  };
  for (size_t t = 0; t < joints.size(); ++t)
    for (size_t k = 0; k < kArmJoints.size(); ++k)
      mean[k] += relative(t, k) / double(joints.size());
  double sum = 0;
  for (size_t t = 0; t < joints.size(); ++t)
    for (size_t k = 0; k < kArmJoints.size(); ++k) sum += (relative(t, k) - mean[k]).lpNorm<1>();
  return sum / double(joints.size());
}

const SpeakerFit& speaker_fit(uint64_t seed) {
  static std::map<uint64_t, SpeakerFit> fits;
  auto it = fits.find(seed);
  if (it == fits.end()) it = fits.emplace(seed, fit_speaker(seed)).first;
  return it->second;
}

// Speakers 1 and 3 of the demo leaned 18-29 degrees in their fits before the lean prior.
TEST(SpeakerFit, AnUprightSpeakerIsFittedUpright) {
  for (uint64_t seed : {1, 3}) {
    const SpeakerFit& r = speaker_fit(seed);
    const double truth = lean_degrees(r.truth.poses.data());
    const double fitted = lean_degrees(r.fits.front().variables.global_orient.data());
    std::printf("speaker %d: lean %.1f degrees fitted, %.1f true\n", int(seed), fitted, truth);
    EXPECT_LT(std::abs(fitted - truth), 8.0) << "speaker " << seed;
  }
}

// The seed's omega = 1e2 on axis-angle values lets the forearms drift and flip along the
// camera's axis, moving several times as much as the speaker's (docs/fitting.md "The fit on the
// demo's speakers" has the measurements).
TEST(SpeakerFit, TheArmsMoveAsMuchAsTheSpeakersDo) {
  const body::Model& m = procedural_model();
  const body::JointSubset subset = body::joint_subset(m);
  for (uint64_t seed : {1, 3}) {
    const SpeakerFit& r = speaker_fit(seed);
    std::vector<std::vector<double>> truth, fitted;
    for (int t = 0; t < r.truth.frames; ++t) {
      truth.push_back(body::posed_joints(m, subset, r.truth.frame(m, t)));
      fitted.push_back(r.fits[size_t(t)].joints);
    }
    const double ratio = arm_motion(fitted) / arm_motion(truth);
    std::printf("speaker %d: elbows and wrists move %.2f x the truth's (%.3f m over %d frames)\n",
                int(seed), ratio, arm_motion(truth), r.truth.frames);
    EXPECT_LT(ratio, 1.5) << "speaker " << seed;
    EXPECT_GT(ratio, 0.5) << "speaker " << seed;
  }
}

// The hand's keypoints look much the same with the hand turned around: without the wrist's
// range limit a fit can turn a wrist past 3 radians and keep it there (the speaker's own wrists
// stay within 0.5).
TEST(SpeakerFit, TheHandsAreNotTurnedAround) {
  for (uint64_t seed : {1, 3}) {
    const SpeakerFit& r = speaker_fit(seed);
    double truth = 0, fitted = 0;
    for (int t = 0; t < r.truth.frames; ++t)
      for (int wrist : {20, 21}) {
        const double* w = r.truth.poses.data() + size_t(t) * body::kFullPose + 3 * wrist;
        const double* f = r.fits[size_t(t)].variables.body_pose.data() + 3 * (wrist - 1);
        truth = std::max(truth, std::hypot(w[0], w[1], w[2]));
        fitted = std::max(fitted, std::hypot(f[0], f[1], f[2]));
      }
    std::printf("speaker %d: wrists turned up to %.2f rad fitted, %.2f true\n", int(seed), fitted,
                truth);
    EXPECT_LT(fitted, 1.2) << "speaker " << seed;
  }
}

}  // namespace
}  // namespace vkg::fitting
