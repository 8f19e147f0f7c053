#include "fitting/joint_jacobian.h"

#include <ceres/jet.h>

#include <algorithm>

namespace vkg::fitting {
namespace {

using M3 = std::array<double, 9>;
using V3 = std::array<double, 3>;

M3 mul(const M3& a, const M3& b) {
  M3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  return c;
}
M3 mul_transposed(const M3& a, const M3& b) {  // a * b^T
  M3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c[3 * i + j] =
          a[3 * i] * b[3 * j] + a[3 * i + 1] * b[3 * j + 1] + a[3 * i + 2] * b[3 * j + 2];
  return c;
}
V3 rotate(const M3& a, const double* x) {
  return {a[0] * x[0] + a[1] * x[1] + a[2] * x[2], a[3] * x[0] + a[4] * x[1] + a[5] * x[2],
          a[6] * x[0] + a[7] * x[1] + a[8] * x[2]};
}

constexpr M3 kIdentity = {1, 0, 0, 0, 1, 0, 0, 0, 1};

}  // namespace

JointJacobian::JointJacobian(const body::Model& model)
    : model_(model), subset_(body::joint_subset(model)), L_(model.num_shape_coefficients()) {
  const size_t n = subset_.vertices.size();
  influences_.resize(n);
  corrective_joints_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    for (int j = 0; j < body::kJoints; ++j) {
      const double w = subset_.weights[i * body::kJoints + j];
      if (w != 0.0) influences_[i].push_back({j, w});
    }
    for (int k = 1; k < body::kJoints; ++k) {
      bool any = false;
      for (int c = 0; c < 3 && !any; ++c) {
        const double* dirs = subset_.posedirs.data() + (3 * i + c) * body::kPoseFeatures;
        for (int e = 0; e < 9; ++e) any = any || dirs[9 * (k - 1) + e] != 0.0;
      }
      if (any) corrective_joints_[i].push_back(k);
    }
  }
  chain_.resize(body::kJoints);
  for (int j = 0; j < body::kJoints; ++j)
    for (int a = j; a >= 0; a = model.parents[a]) chain_[j].push_back(a);
}

void JointJacobian::evaluate(const double* coeffs, const double* pose, const double* translation,
                             bool pose_derivatives, bool shape_derivatives,
                             PosedJoints& out) const {
  constexpr int J = body::kJoints, P = body::kFullPose;
  const int L = L_;
  const size_t n = subset_.vertices.size();

  std::array<double, 3 * J> rest;
  for (int r = 0; r < 3 * J; ++r) {
    double sum = subset_.joint_template[r];
    for (int l = 0; l < L; ++l) sum += coeffs[l] * subset_.joint_dirs[size_t(r) * L + l];
    rest[r] = sum;
  }

  // Rotations and their derivatives with respect to their own three values.
  using Jet3 = ceres::Jet<double, 3>;
  std::array<M3, J> R;
  std::array<std::array<M3, 3>, J> dR;
  for (int j = 0; j < J; ++j) {
    Jet3 r[3];
    for (int a = 0; a < 3; ++a) r[a] = Jet3(pose[3 * j + a], a);
    const body::Mat3<Jet3> Rj = body::rodrigues(r);
    for (int e = 0; e < 9; ++e) {
      R[j][e] = Rj[e].a;
      for (int a = 0; a < 3; ++a) dR[j][a][e] = Rj[e].v[a];
    }
  }

  std::array<M3, J> G;  // global rotations
  std::array<V3, J> p;  // posed joints before translation
  for (int i = 0; i < J; ++i) {
    const int parent = model_.parents[i];
    if (parent < 0) {
      G[i] = R[i];
      p[i] = {rest[3 * i], rest[3 * i + 1], rest[3 * i + 2]};
      continue;
    }
    G[i] = mul(G[parent], R[i]);
    const double rel[3] = {rest[3 * i] - rest[3 * parent], rest[3 * i + 1] - rest[3 * parent + 1],
                           rest[3 * i + 2] - rest[3 * parent + 2]};
    const V3 moved = rotate(G[parent], rel);
    for (int c = 0; c < 3; ++c) p[i][c] = moved[c] + p[parent][c];
  }

  std::vector<double> feature(body::kPoseFeatures);
  for (int j = 1; j < J; ++j)
    for (int e = 0; e < 9; ++e) feature[9 * (j - 1) + e] = R[j][e] - kIdentity[e];

  // Subset vertices: shaped, corrected, then moved by each influencing joint (q) and blended.
  std::vector<double> v(3 * n);
  std::vector<M3> skin_rotation(n);
  std::vector<std::vector<V3>> moved(n);
  for (size_t i = 0; i < n; ++i) {
    double x[3];
    for (int c = 0; c < 3; ++c) {
      const size_t r = 3 * i + c;
      double sum = subset_.v_template[r];
      for (int l = 0; l < L; ++l) sum += coeffs[l] * subset_.shapedirs[r * L + l];
      const double* dirs = subset_.posedirs.data() + r * body::kPoseFeatures;
      for (int k : corrective_joints_[i])
        for (int e = 0; e < 9; ++e) sum += feature[9 * (k - 1) + e] * dirs[9 * (k - 1) + e];
      x[c] = sum;
    }
    M3 Mv{};
    V3 blended{};
    for (const Influence& in : influences_[i]) {
      const double local[3] = {x[0] - rest[3 * in.joint], x[1] - rest[3 * in.joint + 1],
                               x[2] - rest[3 * in.joint + 2]};
      V3 q = rotate(G[in.joint], local);
      for (int c = 0; c < 3; ++c) {
        q[c] += p[in.joint][c];
        blended[c] += in.weight * q[c];
      }
      for (int e = 0; e < 9; ++e) Mv[e] += in.weight * G[in.joint][e];
      moved[i].push_back(q);
    }
    skin_rotation[i] = Mv;
    for (int c = 0; c < 3; ++c) v[3 * i + c] = blended[c];
  }

  out.joints.assign(kJointRows, 0.0);
  for (int i = 0; i < J; ++i)
    for (int c = 0; c < 3; ++c) out.joints[3 * i + c] = p[i][c];
  for (size_t k = 0; k < subset_.corners.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      double sum = 0;
      for (int q = 0; q < 3; ++q) sum += subset_.bary[k][q] * v[3 * subset_.corners[k][q] + c];
      out.joints[3 * (body::kFirstVertexJoint + k) + c] = sum;
    }
  for (int r = 0; r < kJointRows; ++r) out.joints[r] += translation[r % 3];

  out.d_pose.clear();
  out.d_shape.clear();
  if (pose_derivatives) {
    // Omega_ka = G_parent(k) dR_k/da G_k^T.
    std::array<std::array<M3, 3>, J> omega;
    for (int k = 0; k < J; ++k) {
      const M3& Gp = model_.parents[k] < 0 ? kIdentity : G[model_.parents[k]];
      for (int a = 0; a < 3; ++a) omega[k][a] = mul_transposed(mul(Gp, dR[k][a]), G[k]);
    }
    out.d_pose.assign(size_t(kJointRows) * P, 0.0);
    auto add_turn = [&](double* rows, int k, const V3& x, double scale) {
      const double d[3] = {x[0] - p[k][0], x[1] - p[k][1], x[2] - p[k][2]};
      for (int a = 0; a < 3; ++a) {
        const V3 m = rotate(omega[k][a], d);
        for (int c = 0; c < 3; ++c) rows[size_t(c) * P + 3 * k + a] += scale * m[c];
      }
    };
    for (int i = 0; i < J; ++i)
      for (size_t s = 1; s < chain_[i].size(); ++s)
        add_turn(out.d_pose.data() + size_t(3 * i) * P, chain_[i][s], p[i], 1.0);

    std::vector<double> dv(3 * n * P, 0.0);
    for (size_t i = 0; i < n; ++i) {
      double* rows = dv.data() + 3 * i * P;
      for (size_t w = 0; w < influences_[i].size(); ++w) {
        const Influence& in = influences_[i][w];
        for (int k : chain_[in.joint]) add_turn(rows, k, moved[i][w], in.weight);
      }
      for (int k : corrective_joints_[i]) {
        for (int a = 0; a < 3; ++a) {
          double local[3];
          for (int c = 0; c < 3; ++c) {
            const double* dirs =
                subset_.posedirs.data() + (3 * i + c) * body::kPoseFeatures + 9 * (k - 1);
            double sum = 0;
            for (int e = 0; e < 9; ++e) sum += dirs[e] * dR[k][a][e];
            local[c] = sum;
          }
          const V3 m = rotate(skin_rotation[i], local);
          for (int c = 0; c < 3; ++c) rows[size_t(c) * P + 3 * k + a] += m[c];
        }
      }
    }
    for (size_t k = 0; k < subset_.corners.size(); ++k) {
      double* row = out.d_pose.data() + size_t(3 * (body::kFirstVertexJoint + k)) * P;
      for (int q = 0; q < 3; ++q) {
        const double b = subset_.bary[k][q];
        if (b == 0.0) continue;
        const double* src = dv.data() + 3 * size_t(subset_.corners[k][q]) * P;
        for (int e = 0; e < 3 * P; ++e) row[e] += b * src[e];
      }
    }
  }

  if (shape_derivatives) {
    // D_i = D_parent + G_parent (Jd_i - Jd_parent); D_root = Jd_root.
    out.d_shape.assign(size_t(kJointRows) * L, 0.0);
    const double* Jd = subset_.joint_dirs.data();
    for (int i = 0; i < J; ++i) {
      const int parent = model_.parents[i];
      double* D = out.d_shape.data() + size_t(3 * i) * L;
      for (int l = 0; l < L; ++l) {
        if (parent < 0) {
          for (int c = 0; c < 3; ++c) D[c * L + l] = Jd[size_t(3 * i + c) * L + l];
          continue;
        }
        double rel[3];
        for (int c = 0; c < 3; ++c)
          rel[c] = Jd[size_t(3 * i + c) * L + l] - Jd[size_t(3 * parent + c) * L + l];
        const V3 m = rotate(G[parent], rel);
        const double* Dp = out.d_shape.data() + size_t(3 * parent) * L;
        for (int c = 0; c < 3; ++c) D[c * L + l] = Dp[c * L + l] + m[c];
      }
    }
    std::vector<double> dv(3 * n * L, 0.0);
    for (size_t i = 0; i < n; ++i)
      for (const Influence& in : influences_[i]) {
        const double* D = out.d_shape.data() + size_t(3 * in.joint) * L;
        for (int l = 0; l < L; ++l) {
          double local[3];
          for (int c = 0; c < 3; ++c)
            local[c] =
                subset_.shapedirs[(3 * i + c) * L + l] - Jd[size_t(3 * in.joint + c) * L + l];
          const V3 m = rotate(G[in.joint], local);
          for (int c = 0; c < 3; ++c) dv[(3 * i + c) * L + l] += in.weight * (m[c] + D[c * L + l]);
        }
      }
    for (size_t k = 0; k < subset_.corners.size(); ++k) {
      double* row = out.d_shape.data() + size_t(3 * (body::kFirstVertexJoint + k)) * L;
      for (int q = 0; q < 3; ++q) {
        const double b = subset_.bary[k][q];
        const double* src = dv.data() + 3 * size_t(subset_.corners[k][q]) * L;
        for (int e = 0; e < 3 * L; ++e) row[e] += b * src[e];
      }
    }
  }
}

}  // namespace vkg::fitting
