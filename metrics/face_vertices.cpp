#include "metrics/face_vertices.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "body/lbs.h"
#include "body/params.h"

namespace vkg::metrics {
namespace {

constexpr int kJawJoint = 22;                     // SMPL-X joint order (body/joint_map.h)
constexpr int kJawFeature = 9 * (kJawJoint - 1);  // its (R - I) in body::pose_feature's order
constexpr int kJawFeatures = 9;
// Frames posed by one matrix product: enough to make it compute-bound, few enough that a
// chunk of a full SMPL-X face stays a few megabytes.
constexpr int kChunk = 64;

// Per model vertex, its weight on the jaw and the joints below it, which all move by the jaw's
// transform when they do not rotate themselves.
std::vector<double> jaw_weights(const body::Model& model) {
  std::array<bool, body::kJoints> below_jaw{};
  below_jaw[kJawJoint] = true;
  for (int j = kJawJoint + 1; j < body::kJoints; ++j) below_jaw[j] = below_jaw[model.parents[j]];
  std::vector<double> weights(size_t(model.num_vertices), 0.0);
  for (int v = 0; v < model.num_vertices; ++v)
    for (int j = kJawJoint; j < body::kJoints; ++j)
      if (below_jaw[j]) weights[v] += model.weights[size_t(v) * body::kJoints + j];
  return weights;
}

double weight_sum(const body::Model& model, int v) {
  const double* w = model.weights.data() + size_t(v) * body::kJoints;
  double sum = 0;
  for (int j = 0; j < body::kJoints; ++j) sum += w[j];
  return sum;
}

// shapedirs' expression column `e` at coordinate row `row` (3 vertex + axis).
double expression_direction(const body::Model& model, size_t row, int e) {
  return model.shapedirs[row * size_t(model.num_shape_coefficients()) + model.num_betas + e];
}

bool moves_with_expression(const body::Model& model, int v) {
  for (int c = 0; c < 3; ++c)
    for (int e = 0; e < model.num_expression; ++e)
      if (expression_direction(model, 3 * size_t(v) + c, e) != 0.0) return true;
  return false;
}

// v_template + shapedirs betas at coordinate row `row`.
double shaped_rest(const body::Model& model, size_t row, std::span<const double> betas) {
  const double* dirs = model.shapedirs.data() + row * size_t(model.num_shape_coefficients());
  double sum = model.v_template[row];
  for (int l = 0; l < model.num_betas && l < int(betas.size()); ++l) sum += betas[l] * dirs[l];
  return sum;
}

}  // namespace

FaceModel::FaceModel(const body::Model& model, std::span<const double> betas)
    : expressions_(model.num_expression) {
  const std::vector<double> jaw = jaw_weights(model);
  for (int v = 0; v < model.num_vertices; ++v)
    if (jaw[v] != 0.0 || moves_with_expression(model, v)) vertices_.push_back(v);

  const int n = count();
  rest_.resize(3 * n);
  directions_.resize(3 * n, expressions_ + kJawFeatures);
  jaw_weight_.resize(n);
  weight_sum_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int v = vertices_[i];
    jaw_weight_[i] = jaw[v];
    weight_sum_[i] = weight_sum(model, v);
    for (int c = 0; c < 3; ++c) {
      const size_t row = 3 * size_t(v) + c;
      rest_[3 * i + c] = shaped_rest(model, row, betas);
      for (int e = 0; e < expressions_; ++e)
        directions_(3 * i + c, e) = expression_direction(model, row, e);
      for (int k = 0; k < kJawFeatures; ++k)
        directions_(3 * i + c, expressions_ + k) =
            model.posedirs[row * body::kPoseFeatures + kJawFeature + k];
    }
  }

  // J_jaw = J_regressor[jaw] (v_template + shapedirs [betas | expression]), over every vertex
  // the regressor reads, split into the shape's part and each expression's.
  jaw_rest_.setZero();
  jaw_shift_.setZero(3, expressions_);
  const double* regressor = model.j_regressor.data() + size_t(kJawJoint) * model.num_vertices;
  for (int v = 0; v < model.num_vertices; ++v) {
    if (regressor[v] == 0.0) continue;
    for (int c = 0; c < 3; ++c) {
      const size_t row = 3 * size_t(v) + c;
      jaw_rest_[c] += regressor[v] * shaped_rest(model, row, betas);
      for (int e = 0; e < expressions_; ++e)
        jaw_shift_(c, e) += regressor[v] * expression_direction(model, row, e);
    }
  }
}

std::vector<double> FaceModel::positions(const body::Motion& motion, int first, int frames) const {
  if (first < 0 || frames < 0 || first + frames > motion.frames)
    throw std::out_of_range("face positions of frames " + std::to_string(first) + " + " +
                            std::to_string(frames) + " of " + std::to_string(motion.frames));
  const int stride = motion.expression_count();
  const int used = std::min(expressions_, stride);
  Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero(directions_.cols(), frames);
  std::vector<body::Mat3<double>> rotations(static_cast<size_t>(frames));
  Eigen::Matrix3Xd joints(3, frames);
  for (int f = 0; f < frames; ++f) {
    const size_t t = size_t(first + f);
    for (int e = 0; e < used; ++e) coefficients(e, f) = motion.expressions[t * stride + e];
    rotations[f] = body::rodrigues(motion.poses.data() + t * body::kFullPose + 3 * kJawJoint);
    for (int k = 0; k < kJawFeatures; ++k)
      coefficients(expressions_ + k, f) = rotations[f][k] - (k % 4 == 0 ? 1.0 : 0.0);
    joints.col(f) = jaw_rest_ + jaw_shift_ * coefficients.col(f).head(expressions_);
  }

  Eigen::MatrixXd posed = directions_ * coefficients;
  posed.colwise() += rest_;
  using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  for (int f = 0; f < frames; ++f) {
    const Eigen::Map<const RowMajor3> R(rotations[f].data());
    const Eigen::Vector3d J = joints.col(f);
    for (int i = 0; i < count(); ++i) {
      auto p = posed.block<3, 1>(3 * i, f);
      const double w = jaw_weight_[i];
      p = (weight_sum_[i] - w) * p + w * (R * (p - J) + J);
    }
  }
  return std::vector<double>(posed.data(), posed.data() + posed.size());
}

void FaceErrorSums::add(const FaceErrorSums& other) {
  squared += other.squared;
  vertex_frames += other.vertex_frames;
  velocity += other.velocity;
  vertex_steps += other.vertex_steps;
}

FaceErrorSums face_error_sums(const FaceModel& face, const body::Motion& reference,
                              const body::Motion& generated) {
  if (reference.frames != generated.frames)
    throw std::invalid_argument("face errors: the reference has " +
                                std::to_string(reference.frames) + " frames, the motion " +
                                std::to_string(generated.frames));
  const int frames = reference.frames;
  const size_t values = 3 * size_t(face.count());
  FaceErrorSums sums;
  // Each chunk but the first starts a frame early, for the velocity across its boundary.
  for (int first = 0; first < frames; first += kChunk) {
    const int begin = std::max(first - 1, 0), end = std::min(first + kChunk, frames);
    const std::vector<double> ref = face.positions(reference, begin, end - begin);
    const std::vector<double> gen = face.positions(generated, begin, end - begin);
    auto difference = [&](int t, size_t k) {
      const size_t at = size_t(t - begin) * values + k;
      return gen[at] - ref[at];
    };
    for (int t = first; t < end; ++t)
      for (size_t k = 0; k < values; ++k) {
        const double d = difference(t, k);
        sums.squared += d * d;
        // The velocity difference is the frame difference of the position difference.
        if (t > 0) sums.velocity += std::abs(d - difference(t - 1, k));
      }
  }
  sums.vertex_frames = (long long)frames * face.count();
  sums.vertex_steps = (long long)std::max(frames - 1, 0) * face.count();
  return sums;
}

}  // namespace vkg::metrics
