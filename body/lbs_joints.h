#pragma once
// The 127 posed joints without posing the whole mesh, for fitting: J_regressor is folded
// into the blend shapes once (J = J_template + J_dirs * [betas | expression], the same
// linear map as regressing the shaped mesh), and only the few vertices that the vertex
// joints and face landmarks read (at most 21 + 51 * 3) are shaped, corrected and skinned.
// Same steps and results as lbs() (to rounding), at a cost that suits ceres::Jet.
#include <array>
#include <cstdint>
#include <vector>

#include "body/lbs.h"

namespace vkg::body {

struct JointSubset {
  std::vector<double> joint_template;  // 55 x 3
  std::vector<double> joint_dirs;      // (55*3) x (num_betas + num_expression)
  std::vector<uint32_t> vertices;      // mesh ids of the vertices the extra joints read
  std::vector<double> v_template;      // per subset vertex: 3
  std::vector<double> shapedirs;       // per subset vertex: 3 x L
  std::vector<double> posedirs;        // per subset vertex: 3 x 486
  std::vector<double> weights;         // per subset vertex: 55
  // Joints 55..126: three subset vertices and their weights each (a vertex joint is one
  // vertex with weight 1).
  std::vector<std::array<uint32_t, 3>> corners;
  std::vector<std::array<double, 3>> bary;
};

JointSubset joint_subset(const Model& m);

// 127 x 3, translation included.
template <typename T>
std::vector<T> posed_joints(const Model& m, const JointSubset& s, const FrameParams<T>& p) {
  const int L = m.num_shape_coefficients();
  std::vector<T> coeffs(size_t(L), T(0));
  for (int l = 0; l < m.num_betas && l < int(p.betas.size()); ++l) coeffs[l] = p.betas[l];
  for (int l = 0; l < m.num_expression && l < int(p.expression.size()); ++l)
    coeffs[m.num_betas + l] = p.expression[l];
  std::vector<T> J(3 * kJoints);
  for (int r = 0; r < 3 * kJoints; ++r) {
    T sum = T(s.joint_template[r]);
    for (int l = 0; l < L; ++l) sum += coeffs[l] * s.joint_dirs[size_t(r) * L + l];
    J[r] = sum;
  }
  const std::array<T, kFullPose> pose = to_full_pose(p);
  std::vector<Mat3<T>> R = joint_rotations<T>(pose);
  const std::vector<T> feature = pose_feature(R);
  Chain<T> chain = kinematic_chain(m, R, J);

  const size_t n = s.vertices.size();
  std::vector<T> v(3 * n);
  for (size_t i = 0; i < n; ++i) {
    T x[3];
    for (int c = 0; c < 3; ++c) {
      const size_t r = 3 * i + c;
      T sum = T(s.v_template[r]);
      for (int l = 0; l < L; ++l) sum += coeffs[l] * s.shapedirs[r * L + l];
      const double* dirs = s.posedirs.data() + r * kPoseFeatures;
      for (int q = 0; q < kPoseFeatures; ++q)
        if (dirs[q] != 0.0) sum += feature[q] * dirs[q];
      x[c] = sum;
    }
    std::array<T, 12> Tv;
    Tv.fill(T(0));
    for (int j = 0; j < kJoints; ++j) {
      const double w = s.weights[i * kJoints + j];
      if (w == 0.0) continue;
      for (int e = 0; e < 12; ++e) Tv[e] += w * chain.transforms[12 * j + e];
    }
    for (int r = 0; r < 3; ++r)
      v[3 * i + r] = Tv[4 * r] * x[0] + Tv[4 * r + 1] * x[1] + Tv[4 * r + 2] * x[2] + Tv[4 * r + 3];
  }

  std::vector<T> out(3 * kAllJoints, T(0));
  std::copy(chain.posed_joints.begin(), chain.posed_joints.end(), out.begin());
  for (size_t k = 0; k < s.corners.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      T sum = T(0);
      for (int q = 0; q < 3; ++q) sum += s.bary[k][q] * v[3 * size_t(s.corners[k][q]) + c];
      out[3 * (kFirstVertexJoint + k) + c] = sum;
    }
  for (size_t i = 0; i < out.size(); ++i) out[i] += p.translation[i % 3];
  return out;
}

}  // namespace vkg::body
