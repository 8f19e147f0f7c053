#include "fitting/keypoint_cost.h"

#include <cmath>

#include "fitting/priors.h"

namespace vkg::fitting {

FrameVariables FrameVariables::zero(const body::Model& model) {
  FrameVariables v;
  v.expression.assign(size_t(model.num_expression), 0.0);
  v.betas.assign(size_t(model.num_betas), 0.0);
  return v;
}

std::array<double*, kNumBlocks> FrameVariables::blocks() {
  return {translation.data(), global_orient.data(), body_pose.data(),  jaw.data(),
          left_hand.data(),   right_hand.data(),    expression.data(), betas.data()};
}

std::array<int, kNumBlocks> FrameVariables::block_sizes() const {
  return {3,
          3,
          body::kBodyPose,
          3,
          kHandComponents,
          kHandComponents,
          int(expression.size()),
          int(betas.size())};
}

std::vector<double> FrameVariables::shape_coefficients() const {
  std::vector<double> c = betas;
  c.insert(c.end(), expression.begin(), expression.end());
  return c;
}

std::array<double, body::kFullPose> FrameVariables::full_pose(const body::Model& model) const {
  body::FrameParams<double> p = params(model);
  return body::to_full_pose(p);
}

body::FrameParams<double> FrameVariables::params(const body::Model& model) const {
  body::FrameParams<double> p = body::FrameParams<double>::zero(model);
  p.betas = betas;
  p.expression = expression;
  p.global_orient = global_orient;
  p.body_pose = body_pose;
  p.jaw = jaw;
  p.left_hand = body::hand_pose_from_pca<double>(model, body::Side::Left, left_hand, false);
  p.right_hand = body::hand_pose_from_pca<double>(model, body::Side::Right, right_hand, false);
  p.translation = translation;
  return p;
}

FrameCost::FrameCost(const body::Model& model, const JointJacobian& jacobian, const Camera& camera,
                     std::vector<PointTarget> points, std::vector<StillTarget> still)
    : model_(model),
      jacobian_(jacobian),
      camera_(camera),
      points_(std::move(points)),
      still_(std::move(still)) {
  set_num_residuals(int(2 * points_.size() + 3 * still_.size()));
  auto* sizes = mutable_parameter_block_sizes();
  *sizes = {3,
            3,
            body::kBodyPose,
            3,
            kHandComponents,
            kHandComponents,
            model.num_expression,
            model.num_betas};
}

bool FrameCost::Evaluate(double const* const* x, double* residuals, double** jacobians) const {
  constexpr int P = body::kFullPose;
  const int B = model_.num_betas, E = model_.num_expression, L = B + E;
  FrameVariables v = FrameVariables::zero(model_);
  std::copy(x[kTranslation], x[kTranslation] + 3, v.translation.begin());
  std::copy(x[kGlobalOrient], x[kGlobalOrient] + 3, v.global_orient.begin());
  std::copy(x[kBodyPose], x[kBodyPose] + body::kBodyPose, v.body_pose.begin());
  std::copy(x[kJaw], x[kJaw] + 3, v.jaw.begin());
  std::copy(x[kLeftHand], x[kLeftHand] + kHandComponents, v.left_hand.begin());
  std::copy(x[kRightHand], x[kRightHand] + kHandComponents, v.right_hand.begin());
  std::copy(x[kExpression], x[kExpression] + E, v.expression.begin());
  std::copy(x[kBetas], x[kBetas] + B, v.betas.begin());
  const std::vector<double> coeffs = v.shape_coefficients();
  const auto pose = v.full_pose(model_);

  auto wants = [jacobians](int b) { return jacobians && jacobians[b]; };
  const bool pose_jac = wants(kGlobalOrient) || wants(kBodyPose) || wants(kJaw) ||
                        wants(kLeftHand) || wants(kRightHand);
  const bool shape_jac = wants(kExpression) || wants(kBetas);
  PosedJoints posed;
  jacobian_.evaluate(coeffs.data(), pose.data(), v.translation.data(), pose_jac, shape_jac, posed);

  const int sizes[kNumBlocks] = {3, 3, body::kBodyPose, 3, kHandComponents, kHandComponents, E, B};
  if (jacobians)
    for (int b = 0; b < kNumBlocks; ++b)
      if (jacobians[b]) std::fill(jacobians[b], jacobians[b] + num_residuals() * sizes[b], 0.0);

  // One residual row's derivative with respect to the joint's three coordinates, spread onto
  // the parameter blocks.
  std::vector<double> pose_row(P);
  std::vector<double> shape_row(static_cast<size_t>(L));
  auto spread = [&](int row, int joint, const double g[3]) {
    if (!jacobians) return;
    if (wants(kTranslation))
      for (int c = 0; c < 3; ++c) jacobians[kTranslation][row * 3 + c] = g[c];
    if (pose_jac) {
      const double* d = posed.d_pose.data() + size_t(3 * joint) * P;
      for (int q = 0; q < P; ++q) pose_row[q] = g[0] * d[q] + g[1] * d[P + q] + g[2] * d[2 * P + q];
      auto copy = [&](int b, int first, int count) {
        if (wants(b))
          for (int q = 0; q < count; ++q) jacobians[b][row * count + q] = pose_row[first + q];
      };
      copy(kGlobalOrient, 0, 3);
      copy(kBodyPose, 3, body::kBodyPose);
      copy(kJaw, 66, 3);
      for (int side = 0; side < 2; ++side) {
        const int b = side == 0 ? kLeftHand : kRightHand;
        if (!wants(b)) continue;
        const int first = side == 0 ? 75 : 120;
        const auto& comp = model_.hand_components[side];
        for (int k = 0; k < kHandComponents; ++k) {
          double sum = 0;
          for (int i = 0; i < body::kHandPose; ++i)
            sum += pose_row[first + i] * comp[size_t(k) * body::kHandPose + i];
          jacobians[b][row * kHandComponents + k] = sum;
        }
      }
    }
    if (shape_jac) {
      const double* d = posed.d_shape.data() + size_t(3 * joint) * L;
      for (int l = 0; l < L; ++l)
        shape_row[l] = g[0] * d[l] + g[1] * d[L + l] + g[2] * d[2 * L + l];
      if (wants(kBetas))
        for (int l = 0; l < B; ++l) jacobians[kBetas][row * B + l] = shape_row[l];
      if (wants(kExpression))
        for (int l = 0; l < E; ++l) jacobians[kExpression][row * E + l] = shape_row[B + l];
    }
  };

  // Geman-McClure as a residual: e = w s r / sqrt(s^2 + r^2), so e^2 = w^2 rho(r).
  const double s = kGemanMcClureSigma, s2 = s * s;
  int row = 0;
  for (const PointTarget& t : points_) {
    const double* X = posed.joints.data() + 3 * t.joint;
    const double Z = std::max(X[2], 1e-6);
    const double u = camera_.focal * X[0] / Z + camera_.cx();
    const double w = camera_.focal * X[1] / Z + camera_.cy();
    const double r[2] = {u - t.x, w - t.y};
    for (int a = 0; a < 2; ++a) {
      const double q = s2 + r[a] * r[a];
      residuals[row] = t.weight * s * r[a] / std::sqrt(q);
      const double de = t.weight * s2 * s / (q * std::sqrt(q));
      double g[3] = {0, 0, 0};
      g[a] = de * camera_.focal / Z;
      g[2] = -de * camera_.focal * X[a] / (Z * Z);
      spread(row, t.joint, g);
      ++row;
    }
  }
  for (const StillTarget& t : still_)
    for (int c = 0; c < 3; ++c) {
      residuals[row] = t.weight * (posed.joints[3 * t.joint + c] - t.position[c]);
      double g[3] = {0, 0, 0};
      g[c] = t.weight;
      spread(row, t.joint, g);
      ++row;
    }
  return true;
}

}  // namespace vkg::fitting
