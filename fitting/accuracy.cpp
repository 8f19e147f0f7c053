#include "fitting/accuracy.h"

#include <Eigen/Geometry>

#include "body/lbs_joints.h"

namespace vkg::fitting {
namespace {

constexpr int kBodyJoints = 22;

}  // namespace

Eigen::Matrix3Xd procrustes(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& target) {
  const Eigen::Matrix4d similarity = Eigen::umeyama(points, target, true);
  return (similarity.topLeftCorner<3, 3>() * points).colwise() + similarity.topRightCorner<3, 1>();
}

JointError& JointError::operator+=(const JointError& other) {
  sum += other.sum;
  aligned_sum += other.aligned_sum;
  joints += other.joints;
  return *this;
}

JointError body_joint_error(const body::Model& model, const std::vector<FrameFit>& fits,
                            const body::Motion& truth) {
  JointError error;
  const body::JointSubset subset = body::joint_subset(model);
  for (size_t t = 0; t < fits.size(); ++t) {
    const std::vector<double> real = body::posed_joints(model, subset, truth.frame(model, int(t)));
    const Eigen::Map<const Eigen::Matrix3Xd> fitted(fits[t].joints.data(), 3, kBodyJoints);
    const Eigen::Map<const Eigen::Matrix3Xd> ideal(real.data(), 3, kBodyJoints);
    error.sum += (fitted - ideal).colwise().norm().sum();
    error.aligned_sum += (procrustes(fitted, ideal) - ideal).colwise().norm().sum();
    error.joints += kBodyJoints;
  }
  return error;
}

}  // namespace vkg::fitting
