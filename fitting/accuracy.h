#pragma once
// How far a fit's 3D body joints are from the truth, where the truth is known (a synthetic
// speaker): in camera coordinates, and after a per-frame similarity alignment that takes out
// the camera's depth-scale ambiguity (a smaller body nearer the camera projects the same).
#include <Eigen/Core>
#include <vector>

#include "body/model.h"
#include "body/motion.h"
#include "fitting/fitter.h"

namespace vkg::fitting {

// `points` moved onto `target` by the rotation, translation and scale that fit best in the
// least-squares sense (Eigen::umeyama).
Eigen::Matrix3Xd procrustes(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& target);

// Summed over SMPL-X's 22 body joints (pelvis to wrists) of every frame.
struct JointError {
  double sum = 0, aligned_sum = 0;  // metres
  long long joints = 0;
  JointError& operator+=(const JointError& other);
  double mean_mm() const { return 1e3 * sum / double(joints); }
  double aligned_mean_mm() const { return 1e3 * aligned_sum / double(joints); }
};

// fits[t] against frame t of `truth`.
JointError body_joint_error(const body::Model& model, const std::vector<FrameFit>& fits,
                            const body::Motion& truth);

}  // namespace vkg::fitting
