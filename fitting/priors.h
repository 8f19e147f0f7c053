#pragma once
// The SMPLify-X objective's constants (docs/references.md "SMPLify-X objective") and the prior
// terms as small Ceres cost functions. Every weight here scales a residual, so it enters the
// loss squared, as in SMPLify-X.
//
// Body-pose prior (VPoser-free, the default and only choice): a Gaussian on the 63 body-pose
// axis-angle values with a diagonal covariance, so its residual (theta - mean) / sigma plays
// the part of VPoser's unit-normal latent under the same stage weights. It is stated, not
// learnt (no pose data set is redistributable here): the mean is a relaxed standing posture
// (arms hanging, rotated 1.2 rad down from SMPL-X's T-pose about z, elbows bent 0.4 rad);
// arms (shoulders, elbows, wrists) get sigma 0.5 rad, neck and head 0.25, spine and collars
// 0.15, legs 0.1, since a speaker's gestures live in the arms (and a looser knee lets the
// bending prior, which favours bent knees, tilt the whole body to keep the feet in place). A
// zero-mean prior would pull the arms towards the T-pose.
//
// Legs the keypoints do not show (a speaker framed from the hips up) stay at the prior's
// mean, so the mean follows the speaker's posture: standing (straight legs) or seated, with
// the synthetic speaker's seated legs (speaker/gesture_rules.cpp): hips R_z(+-0.08) R_x(-1.5),
// thighs forward and a little apart, and knees 1.5 rad about x. The other terms agree with a
// seated mean: the knees' bending prior only penalises bending backwards (its pull at
// 1.5 rad moves the knee some 0.3 degrees), and foot contact only holds feet whose
// keypoints are seen and still, as a seated speaker's planted feet are.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <vector>

namespace vkg::fitting {

inline constexpr double kGemanMcClureSigma = 100.0;  // pixels
inline constexpr double kDataWeightPixels = 1000.0;  // data weight = this / image height
// omega of the seed's motion terms (Eq. 3 of its fitting section), one weight for the body and
// both hands as there. The seed's 1e2 ties the body's VPoser latent in the authors' code; ours
// ties its axis-angle values, where 1e2 lets an arm drift and flip between frames along what
// the image does not show (the forearm toward or away from the camera, the upper arm's
// twist). 1e3 is what refitting the synthetic speakers' keypoints against their truth
// supports (docs/fitting.md).
inline constexpr double kMotionWeight = 1e3;
inline constexpr double kBendingScale = 3.17;         // bending weight = this * body weight
inline constexpr double kDepthWeight = 1e2;           // keeps the camera depth near its start
inline constexpr double kNarrowShouldersPixels = 25;  // below it, also try the body turned
// BODY_25 points SMPLify-X leaves out of the data term: neck and both hips.
inline constexpr std::array<int, 3> kIgnoredBody25 = {1, 9, 12};
// Elbows (body-pose values 52, 55: y) and knees (9, 12: x) and the sign that makes bending
// the wrong way costly: residual exp(sign * theta).
inline constexpr std::array<int, 4> kBendingIndices = {52, 55, 9, 12};
inline constexpr std::array<double, 4> kBendingSigns = {1, -1, -1, -1};
// Shoulders and hips (BODY_25 2, 5, 9, 12): the torso the camera is placed on.
inline constexpr std::array<int, 4> kTorsoBody25 = {2, 5, 9, 12};

struct BodyPosePrior {
  std::array<double, 63> mean{};
  std::array<double, 63> sigma{};
};

enum class Posture { Standing, Seated };

inline constexpr double kSeatedHipFlexion = -1.5;  // about x: the thigh forward
inline constexpr double kSeatedHipSpread = 0.08;   // about z: the left thigh out to +x
inline constexpr double kSeatedKnee = 1.5;         // about x: the shin back under the seat

inline BodyPosePrior body_pose_prior(Posture posture = Posture::Standing) {
  BodyPosePrior p;
  p.sigma.fill(0.15);
  auto joint = [&p](int j, double sigma) {
    for (int a = 0; a < 3; ++a) p.sigma[3 * (j - 1) + a] = sigma;
  };
  for (int j : {16, 17, 18, 19, 20, 21}) joint(j, 0.5);
  for (int j : {12, 15}) joint(j, 0.25);
  for (int j : {1, 2, 4, 5, 7, 8, 10, 11}) joint(j, 0.1);
  p.mean[3 * 15 + 2] = -1.2;  // left shoulder (joint 16), z
  p.mean[3 * 16 + 2] = 1.2;   // right shoulder (17)
  p.mean[3 * 17 + 1] = -0.4;  // left elbow (18), y
  p.mean[3 * 18 + 1] = 0.4;   // right elbow (19)
  if (posture == Posture::Seated) {
    for (int side = 0; side < 2; ++side) {
      const double spread = side == 0 ? kSeatedHipSpread : -kSeatedHipSpread;
      const Eigen::AngleAxisd hip(Eigen::AngleAxisd(spread, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(kSeatedHipFlexion, Eigen::Vector3d::UnitX()));
      const Eigen::Vector3d v = hip.angle() * hip.axis();
      for (int a = 0; a < 3; ++a) p.mean[3 * side + a] = v[a];  // hips: joints 1, 2
      p.mean[3 * (3 + side)] = kSeatedKnee;                     // knees: joints 4, 5
    }
  }
  return p;
}

struct StageWeights {
  double body_pose;  // also the hand-pose prior
  double shape;      // also the expression prior
  std::array<double, 3> jaw;
  double hand_keypoints;
  double face_keypoints;
};

inline constexpr std::array<StageWeights, 5> kStages = {{
    {404.0, 100.0, {4040.0, 40400.0, 40400.0}, 0.0, 0.0},
    {404.0, 50.0, {4040.0, 40400.0, 40400.0}, 0.0, 0.0},
    {57.4, 10.0, {574.0, 5740.0, 5740.0}, 0.0, 0.0},
    {4.78, 5.0, {47.8, 478.0, 478.0}, 0.1, 0.0},
    {4.78, 5.0, {47.8, 478.0, 478.0}, 2.0, 2.0},
}};

// r = scale * (A x - b) on one parameter block: A is rows x cols, row-major.
class LinearPrior : public ceres::CostFunction {
 public:
  LinearPrior(std::vector<double> A, std::vector<double> b, std::vector<double> scale)
      : A_(std::move(A)), b_(std::move(b)), scale_(std::move(scale)) {
    set_num_residuals(int(b_.size()));
    mutable_parameter_block_sizes()->push_back(int(A_.size() / b_.size()));
  }
  // scale * (x - b), elementwise.
  static LinearPrior* diagonal(std::vector<double> b, std::vector<double> scale) {
    std::vector<double> A(b.size() * b.size(), 0.0);
    for (size_t i = 0; i < b.size(); ++i) A[i * b.size() + i] = 1.0;
    return new LinearPrior(std::move(A), std::move(b), std::move(scale));
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const size_t rows = b_.size(), cols = A_.size() / rows;
    for (size_t r = 0; r < rows; ++r) {
      double sum = -b_[r];
      for (size_t c = 0; c < cols; ++c) sum += A_[r * cols + c] * x[0][c];
      residuals[r] = scale_[r] * sum;
      if (jacobians && jacobians[0])
        for (size_t c = 0; c < cols; ++c) jacobians[0][r * cols + c] = scale_[r] * A_[r * cols + c];
    }
    return true;
  }

 private:
  std::vector<double> A_, b_, scale_;
};

// weight * exp(sign * theta) for the elbows and knees, on the 63 body-pose values.
class BendingPrior : public ceres::SizedCostFunction<4, 63> {
 public:
  explicit BendingPrior(double weight) : weight_(weight) {}
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    if (jacobians && jacobians[0]) std::fill(jacobians[0], jacobians[0] + 4 * 63, 0.0);
    for (int i = 0; i < 4; ++i) {
      const double e = weight_ * std::exp(kBendingSigns[i] * x[0][kBendingIndices[i]]);
      residuals[i] = e;
      if (jacobians && jacobians[0])
        jacobians[0][i * 63 + kBendingIndices[i]] = kBendingSigns[i] * e;
    }
    return true;
  }

 private:
  double weight_;
};

// A wrist turned past kWristLimit, which a hand reaches only at the ends of its range: the
// hand's 2-D keypoints look much the same with the hand turned around (palm to the camera or
// away), and the temporal fit, once carried there, keeps the turned hand. Residual per wrist:
// weight * max(0, |theta| - limit), nothing within the range.
inline constexpr double kWristLimit = 1.0;           // radians
inline constexpr double kWristLimitWeight = 1000.0;  // per radian beyond it
inline constexpr std::array<int, 2> kWristJoints = {20, 21};

class WristLimitPrior : public ceres::SizedCostFunction<2, 63> {
 public:
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    if (jacobians && jacobians[0]) std::fill(jacobians[0], jacobians[0] + 2 * 63, 0.0);
    for (int i = 0; i < 2; ++i) {
      const int at = 3 * (kWristJoints[size_t(i)] - 1);
      const double* w = x[0] + at;
      const double angle = std::hypot(w[0], w[1], w[2]);
      const bool beyond = angle > kWristLimit;
      residuals[i] = beyond ? kWristLimitWeight * (angle - kWristLimit) : 0.0;
      if (beyond && jacobians && jacobians[0])
        for (int a = 0; a < 3; ++a)
          jacobians[0][i * 63 + at + a] = kWristLimitWeight * w[a] / angle;
    }
    return true;
  }
};

// The body's lean toward or away from the camera, which 2-D keypoints barely show: tilting the
// torso by a few tens of degrees shortens it in the image by a few per cent, as much as a
// different shape or depth does. The first frame's fit decides the orientation the whole clip
// keeps; left free, it leans upright speakers by tens of degrees, and the spine and neck bend
// back on every later frame to make up for it (docs/fitting.md has the measurements).
// Residual: weight * (the body's up axis, SMPL-X +y, rotated into camera axes).z, zero for an
// upright body at any turn and roll; the weight is the stage's body-pose weight over
// kLeanSigma, so the lean is held as firmly as the spine.
inline constexpr double kLeanSigma = 0.15;  // radians of lean, as the spine's sigma

struct LeanPrior {
  explicit LeanPrior(double weight) : weight(weight) {}
  template <typename T>
  bool operator()(const T* global_orient, T* residual) const {
    const T up[3] = {T(0), T(1), T(0)};
    T rotated[3];
    ceres::AngleAxisRotatePoint(global_orient, up, rotated);
    residual[0] = T(weight) * rotated[2];
    return true;
  }
  static ceres::CostFunction* create(double weight) {
    return new ceres::AutoDiffCostFunction<LeanPrior, 1, 3>(new LeanPrior(weight));
  }
  double weight;
};

}  // namespace vkg::fitting
