#pragma once
// Joint positions of a motion through the CPU skinning path (body/lbs_joints.h), restricted to
// the upper body, for the motion metrics: every joint above the pelvis that a seated speaker
// moves (spine, neck, head, collars, arms, hands and fingers, jaw and eyes, the nose, eye and
// ear vertices and the fingertips), but not the 51 face landmarks (they would outweigh the
// hands) nor the legs.
#include <span>
#include <vector>

#include "body/lbs_joints.h"
#include "body/motion.h"

namespace vkg::metrics {

// Indices into the 127-joint set.
const std::vector<int>& upper_body_joints();
// The smaller set whose positions and velocities feed the Frechet distance: spine, neck,
// head, collars, shoulders, elbows, wrists, the nose and the ten fingertips.
const std::vector<int>& frechet_joints();

struct JointTrack {
  int frames = 0;
  double fps = 30;
  std::vector<int> joints;        // which of the 127
  std::vector<double> positions;  // [frames, joints.size(), 3], metres
  int count() const { return int(joints.size()); }
  const double* at(int t, int j) const { return positions.data() + (size_t(t) * count() + j) * 3; }
};

JointTrack joint_track(const body::Model& model, const body::JointSubset& subset,
                       const body::Motion& motion, const std::vector<int>& joints);
// The same joints, a subset of `track`'s (which must contain them).
JointTrack select_joints(const JointTrack& track, const std::vector<int>& joints);

}  // namespace vkg::metrics
