#pragma once
// The CPU reference of SMPL-X linear blend skinning, templated on the scalar so that Ceres
// can differentiate it (T = double or ceres::Jet). It follows the published model step by
// step (docs/references.md "LBS, step by step"): blend shapes, joint regression, Rodrigues, pose
// feature, pose correctives, kinematic chain, skinning, then the 127-joint set, translation last.
// Model data are double; every product is formed in T. For the joints alone (fitting), see
// lbs_joints.h, which poses only the vertices the 127-joint set reads.
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "body/joint_map.h"
#include "body/model.h"
#include "body/params.h"

namespace vkg::body {

template <typename T>
using Mat3 = std::array<T, 9>;  // row-major

// R = I + sin(theta) K + (1 - cos(theta)) K^2 with theta = |r + 1e-8| (the epsilon added to
// every component keeps the derivative finite at r = 0) and K the cross-product matrix of
// r / theta.
template <typename T>
Mat3<T> rodrigues(const T* r) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T e0 = r[0] + T(1e-8), e1 = r[1] + T(1e-8), e2 = r[2] + T(1e-8);
  const T theta = sqrt(e0 * e0 + e1 * e1 + e2 * e2);
  const T kx = r[0] / theta, ky = r[1] / theta, kz = r[2] / theta;
  const T s = sin(theta), c = T(1) - cos(theta);
  const Mat3<T> K = {T(0), -kz, ky, kz, T(0), -kx, -ky, kx, T(0)};
  Mat3<T> R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T k2 = K[3 * i] * K[j] + K[3 * i + 1] * K[3 + j] + K[3 * i + 2] * K[6 + j];
      R[3 * i + j] = T(i == j ? 1.0 : 0.0) + s * K[3 * i + j] + c * k2;
    }
  return R;
}

// v_template + sum_l [betas | expression]_l * shapedirs[:, l], V x 3.
template <typename T>
std::vector<T> shaped_vertices(const Model& m, std::span<const T> betas,
                               std::span<const T> expression) {
  const int L = m.num_shape_coefficients();
  std::vector<T> coeffs(size_t(L), T(0));
  for (int l = 0; l < m.num_betas && l < int(betas.size()); ++l) coeffs[l] = betas[l];
  for (int l = 0; l < m.num_expression && l < int(expression.size()); ++l)
    coeffs[m.num_betas + l] = expression[l];
  std::vector<T> v(m.v_template.size());
  for (size_t r = 0; r < v.size(); ++r) {
    T sum = T(m.v_template[r]);
    const double* dirs = m.shapedirs.data() + r * size_t(L);
    for (int l = 0; l < L; ++l) sum += coeffs[l] * dirs[l];
    v[r] = sum;
  }
  return v;
}

// J = J_regressor * v_shaped, 55 x 3 (before pose correctives, so it follows expression too).
template <typename T>
std::vector<T> regress_joints(const Model& m, const std::vector<T>& v_shaped) {
  std::vector<T> J(3 * kJoints, T(0));
  const size_t V = size_t(m.num_vertices);
  for (int j = 0; j < kJoints; ++j) {
    const double* row = m.j_regressor.data() + size_t(j) * V;
    for (size_t v = 0; v < V; ++v) {
      if (row[v] == 0.0) continue;
      for (int c = 0; c < 3; ++c) J[3 * j + c] += row[v] * v_shaped[3 * v + c];
    }
  }
  return J;
}

// Per-joint rotations from a full pose (joint order, 165 values).
template <typename T>
std::vector<Mat3<T>> joint_rotations(std::span<const T, kFullPose> pose) {
  std::vector<Mat3<T>> R(kJoints);
  for (int j = 0; j < kJoints; ++j) R[j] = rodrigues(pose.data() + 3 * j);
  return R;
}

// (R_j - I) for joints 1..54, row-major: feature[(j-1)*9 + 3*row + col].
template <typename T>
std::vector<T> pose_feature(const std::vector<Mat3<T>>& R) {
  std::vector<T> f(kPoseFeatures);
  for (int j = 1; j < kJoints; ++j)
    for (int e = 0; e < 9; ++e) f[9 * (j - 1) + e] = R[j][e] - T(e % 4 == 0 ? 1.0 : 0.0);
  return f;
}

// v_shaped + posedirs * feature, in place.
template <typename T>
void add_pose_correctives(const Model& m, const std::vector<T>& feature, std::vector<T>& v) {
  for (size_t r = 0; r < v.size(); ++r) {
    const float* dirs = m.posedirs.data() + r * size_t(kPoseFeatures);
    T sum = T(0);
    for (int p = 0; p < kPoseFeatures; ++p)
      if (dirs[p] != 0.0f) sum += feature[p] * double(dirs[p]);
    v[r] += sum;
  }
}

template <typename T>
struct Chain {
  std::vector<T> posed_joints;  // 55 x 3, before translation
  std::vector<T> transforms;    // 55 x 12: [R_g | t - R_g J] row-major 3x4, maps rest to posed
};

// G_i = G_parent(i) [R_i | J_i - J_parent(i)]; posed joint = G_i's translation.
template <typename T>
Chain<T> kinematic_chain(const Model& m, const std::vector<Mat3<T>>& R, const std::vector<T>& J) {
  std::vector<std::array<T, 12>> G(kJoints);
  for (int i = 0; i < kJoints; ++i) {
    int parent = m.parents[i];
    T rel[3];
    for (int c = 0; c < 3; ++c)
      rel[c] = parent < 0 ? J[3 * i + c] : J[3 * i + c] - J[3 * parent + c];
    if (parent < 0) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) G[i][4 * r + c] = R[i][3 * r + c];
        G[i][4 * r + 3] = rel[r];
      }
      continue;
    }
    const auto& P = G[parent];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        G[i][4 * r + c] =
            P[4 * r] * R[i][c] + P[4 * r + 1] * R[i][3 + c] + P[4 * r + 2] * R[i][6 + c];
      G[i][4 * r + 3] =
          P[4 * r] * rel[0] + P[4 * r + 1] * rel[1] + P[4 * r + 2] * rel[2] + P[4 * r + 3];
    }
  }
  Chain<T> out;
  out.posed_joints.resize(3 * kJoints);
  out.transforms.resize(12 * kJoints);
  for (int i = 0; i < kJoints; ++i)
    for (int r = 0; r < 3; ++r) {
      out.posed_joints[3 * i + r] = G[i][4 * r + 3];
      T rj =
          G[i][4 * r] * J[3 * i] + G[i][4 * r + 1] * J[3 * i + 1] + G[i][4 * r + 2] * J[3 * i + 2];
      for (int c = 0; c < 3; ++c) out.transforms[12 * i + 4 * r + c] = G[i][4 * r + c];
      out.transforms[12 * i + 4 * r + 3] = G[i][4 * r + 3] - rj;
    }
  return out;
}

// v = (sum_j w_vj A_j) (v_posed, 1), in place; zero weights are skipped.
template <typename T>
void skin_vertices(const Model& m, const std::vector<T>& A, std::vector<T>& v) {
  for (int vi = 0; vi < m.num_vertices; ++vi) {
    std::array<T, 12> Tv;
    Tv.fill(T(0));
    const double* w = m.weights.data() + size_t(vi) * kJoints;
    for (int j = 0; j < kJoints; ++j) {
      if (w[j] == 0.0) continue;
      for (int e = 0; e < 12; ++e) Tv[e] += w[j] * A[12 * j + e];
    }
    T x = v[3 * vi], y = v[3 * vi + 1], z = v[3 * vi + 2];
    for (int r = 0; r < 3; ++r)
      v[3 * vi + r] = Tv[4 * r] * x + Tv[4 * r + 1] * y + Tv[4 * r + 2] * z + Tv[4 * r + 3];
  }
}

template <typename T>
struct Posed {
  std::vector<T> vertices;  // V x 3
  std::vector<T> joints;    // 127 x 3: 55 joints, 21 vertex joints, 51 face landmarks
};

// The full model for one frame.
template <typename T>
Posed<T> lbs(const Model& m, const FrameParams<T>& p) {
  std::vector<T> v = shaped_vertices<T>(m, p.betas, p.expression);
  std::vector<T> J = regress_joints(m, v);
  const std::array<T, kFullPose> pose = to_full_pose(p);
  std::vector<Mat3<T>> R = joint_rotations<T>(pose);
  add_pose_correctives(m, pose_feature(R), v);
  Chain<T> chain = kinematic_chain(m, R, J);
  skin_vertices(m, chain.transforms, v);

  Posed<T> out;
  out.joints.assign(3 * kAllJoints, T(0));
  std::copy(chain.posed_joints.begin(), chain.posed_joints.end(), out.joints.begin());
  for (int k = 0; k < kVertexJoints; ++k)
    for (int c = 0; c < 3; ++c)
      out.joints[3 * (kFirstVertexJoint + k) + c] = v[3 * size_t(kVertexJointIds[k]) + c];
  for (int k = 0; k < m.num_landmarks() && k < kFaceLandmarks; ++k) {
    const uint32_t* corners = m.faces.data() + 3 * size_t(m.landmark_faces[k]);
    for (int c = 0; c < 3; ++c) {
      T sum = T(0);
      for (int q = 0; q < 3; ++q) sum += m.landmark_bary[3 * k + q] * v[3 * size_t(corners[q]) + c];
      out.joints[3 * (kFirstLandmarkJoint + k) + c] = sum;
    }
  }
  for (size_t i = 0; i < v.size(); ++i) v[i] += p.translation[i % 3];
  for (size_t i = 0; i < out.joints.size(); ++i) out.joints[i] += p.translation[i % 3];
  out.vertices = std::move(v);
  return out;
}

}  // namespace vkg::body
