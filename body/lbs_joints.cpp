#include "body/lbs_joints.h"

#include <map>

namespace vkg::body {

JointSubset joint_subset(const Model& m) {
  JointSubset s;
  const int L = m.num_shape_coefficients();
  const size_t V = size_t(m.num_vertices);
  s.joint_template.assign(3 * kJoints, 0.0);
  s.joint_dirs.assign(size_t(3 * kJoints) * L, 0.0);
  for (int j = 0; j < kJoints; ++j)
    for (size_t v = 0; v < V; ++v) {
      const double w = m.j_regressor[size_t(j) * V + v];
      if (w == 0.0) continue;
      for (int c = 0; c < 3; ++c) {
        const size_t r = 3 * v + c;
        s.joint_template[3 * j + c] += w * m.v_template[r];
        for (int l = 0; l < L; ++l)
          s.joint_dirs[size_t(3 * j + c) * L + l] += w * m.shapedirs[r * L + l];
      }
    }

  std::map<uint32_t, uint32_t> slot;  // mesh id -> subset index
  auto use = [&](uint32_t id) {
    auto [it, added] = slot.emplace(id, uint32_t(s.vertices.size()));
    if (added) s.vertices.push_back(id);
    return it->second;
  };
  for (int id : kVertexJointIds) {
    uint32_t i = use(uint32_t(id));
    s.corners.push_back({i, i, i});
    s.bary.push_back({1.0, 0.0, 0.0});
  }
  for (int k = 0; k < m.num_landmarks(); ++k) {
    const uint32_t* f = m.faces.data() + 3 * size_t(m.landmark_faces[k]);
    s.corners.push_back({use(f[0]), use(f[1]), use(f[2])});
    s.bary.push_back(
        {m.landmark_bary[3 * k], m.landmark_bary[3 * k + 1], m.landmark_bary[3 * k + 2]});
  }
  for (uint32_t id : s.vertices) {
    for (int c = 0; c < 3; ++c) {
      const size_t r = 3 * size_t(id) + c;
      s.v_template.push_back(m.v_template[r]);
      s.shapedirs.insert(s.shapedirs.end(), m.shapedirs.begin() + r * L,
                         m.shapedirs.begin() + (r + 1) * L);
      s.posedirs.insert(s.posedirs.end(), m.posedirs.begin() + r * kPoseFeatures,
                        m.posedirs.begin() + (r + 1) * kPoseFeatures);
    }
    s.weights.insert(s.weights.end(), m.weights.begin() + size_t(id) * kJoints,
                     m.weights.begin() + size_t(id + 1) * kJoints);
  }
  return s;
}

}  // namespace vkg::body
