#pragma once
// The 127 posed joints and their exact derivatives with respect to the full pose (165), the
// shape coefficients (betas then expression) and the translation (identity), in closed form
// for the fitter. A rotation of joint k turns every point below it about the posed joint k,
// so one posed point x moves by Omega_ka (x - p_k) with Omega_ka = G_parent(k) dR_k/da G_k^T;
// only each rotation's own 3x3x3 derivative is differentiated (ceres::Jet of size 3), the rest
// is products of doubles. Pose correctives add M_v * posedirs_v * d vec(R_k), with M_v the
// skinning rotation of vertex v. Same joints as body::posed_joints (to rounding); the test
// checks the derivatives against Jets through body::posed_joints.
#include <array>
#include <vector>

#include "body/lbs_joints.h"

namespace vkg::fitting {

inline constexpr int kJointRows = 3 * body::kAllJoints;  // 381

struct PosedJoints {
  std::vector<double> joints;   // 127 x 3, translation included
  std::vector<double> d_pose;   // kJointRows x 165, row-major (empty without derivatives)
  std::vector<double> d_shape;  // kJointRows x L (empty unless asked for)
};

class JointJacobian {
 public:
  explicit JointJacobian(const body::Model& model);

  int num_shape() const { return L_; }
  // coeffs: L values (betas then expression); pose: 165; translation: 3.
  void evaluate(const double* coeffs, const double* pose, const double* translation,
                bool pose_derivatives, bool shape_derivatives, PosedJoints& out) const;

 private:
  const body::Model& model_;
  body::JointSubset subset_;
  int L_ = 0;
  struct Influence {
    int joint;
    double weight;
  };
  std::vector<std::vector<Influence>> influences_;   // per subset vertex: joints with weight
  std::vector<std::vector<int>> corrective_joints_;  // per subset vertex: k with posedirs != 0
  std::vector<std::vector<int>> chain_;              // per joint: itself, then its ancestors
};

}  // namespace vkg::fitting
