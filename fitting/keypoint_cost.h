#pragma once
// The fitter's parameters for one frame and its data term: the confidence-weighted
// Geman-McClure reprojection of the keypoints (and the foot-contact velocity terms), one
// Ceres residual block for the whole frame with the Jacobian in closed form (joint_jacobian.h).
#include <ceres/ceres.h>

#include <array>
#include <vector>

#include "body/model.h"
#include "body/params.h"
#include "fitting/camera.h"
#include "fitting/joint_jacobian.h"

namespace vkg::fitting {

// The parameter blocks, in the order every frame cost takes them. Hands are 12 PCA
// coefficients each (smplx's use_pca with the model's mean hand added, as SMPLify-X fits).
enum Block {
  kTranslation,
  kGlobalOrient,
  kBodyPose,
  kJaw,
  kLeftHand,
  kRightHand,
  kExpression,
  kBetas,
  kNumBlocks
};
inline constexpr int kHandComponents = 12;

struct FrameVariables {
  std::array<double, 3> translation{};
  std::array<double, 3> global_orient{};
  std::array<double, body::kBodyPose> body_pose{};
  std::array<double, 3> jaw{};
  std::array<double, kHandComponents> left_hand{};
  std::array<double, kHandComponents> right_hand{};
  std::vector<double> expression;
  std::vector<double> betas;

  static FrameVariables zero(const body::Model& model);
  std::array<double*, kNumBlocks> blocks();
  std::array<int, kNumBlocks> block_sizes() const;
  // betas then expression, as JointJacobian takes them.
  std::vector<double> shape_coefficients() const;
  std::array<double, body::kFullPose> full_pose(const body::Model& model) const;
  body::FrameParams<double> params(const body::Model& model) const;
};

// A keypoint: the joint it sees, where, and the residual's scale (data weight x keypoint
// weight x confidence).
struct PointTarget {
  int joint;
  double x, y;
  double weight;
};
// A foot joint held near a 3D position (the previous frame's): weight * (X - target).
struct StillTarget {
  int joint;
  std::array<double, 3> position;
  double weight;
};

class FrameCost : public ceres::CostFunction {
 public:
  FrameCost(const body::Model& model, const JointJacobian& jacobian, const Camera& camera,
            std::vector<PointTarget> points, std::vector<StillTarget> still);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const body::Model& model_;
  const JointJacobian& jacobian_;
  Camera camera_;
  std::vector<PointTarget> points_;
  std::vector<StillTarget> still_;
};

}  // namespace vkg::fitting
