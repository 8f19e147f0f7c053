#include "metrics/kinematics.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vkg::metrics {

const std::vector<int>& upper_body_joints() {
  static const std::vector<int> joints = [] {
    std::vector<int> j = {3, 6, 9, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24};
    for (int k = 25; k < 55; ++k) j.push_back(k);  // fingers
    for (int k = 55; k < 60; ++k) j.push_back(k);  // nose, eyes, ears
    for (int k = 66; k < 76; ++k) j.push_back(k);  // fingertips
    return j;
  }();
  return joints;
}

const std::vector<int>& frechet_joints() {
  static const std::vector<int> joints = {3,  6,  9,  12, 13, 14, 15, 16, 17, 18, 19, 20,
                                          21, 55, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75};
  return joints;
}

JointTrack joint_track(const body::Model& model, const body::JointSubset& subset,
                       const body::Motion& motion, const std::vector<int>& joints) {
  JointTrack track;
  track.frames = motion.frames;
  track.fps = motion.frame_rate;
  track.joints = joints;
  track.positions.reserve(size_t(motion.frames) * joints.size() * 3);
  for (int t = 0; t < motion.frames; ++t) {
    const std::vector<double> all = body::posed_joints(model, subset, motion.frame(model, t));
    for (int j : joints)
      track.positions.insert(track.positions.end(), all.begin() + 3 * j, all.begin() + 3 * j + 3);
  }
  return track;
}

JointTrack select_joints(const JointTrack& track, const std::vector<int>& joints) {
  std::vector<int> column;
  for (int j : joints) {
    auto it = std::find(track.joints.begin(), track.joints.end(), j);
    if (it == track.joints.end())
      throw std::invalid_argument("select_joints: joint " + std::to_string(j) + " not tracked");
    column.push_back(int(it - track.joints.begin()));
  }
  JointTrack out;
  out.frames = track.frames;
  out.fps = track.fps;
  out.joints = joints;
  for (int t = 0; t < track.frames; ++t)
    for (int c : column)
      out.positions.insert(out.positions.end(), track.at(t, c), track.at(t, c) + 3);
  return out;
}

}  // namespace vkg::metrics
