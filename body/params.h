#pragma once
// One frame of SMPL-X parameters, templated on the scalar so that fitting can differentiate
// through them, and their conversion to and from the AMASS/BEAT2 `poses` [165] layout:
// global 3 · body 63 · jaw 3 · left eye 3 · right eye 3 · left hand 45 · right hand 45,
// axis-angle, absolute rotations (the hand mean already included). That layout is also the
// per-joint order of the 55 SMPL-X joints, so poses[3*j .. 3*j+2] rotates joint j.
#include <algorithm>
#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "body/model.h"

namespace vkg::body {

inline constexpr int kFullPose = 3 * kJoints;  // 165
inline constexpr int kBodyPose = 63;           // joints 1..21

template <typename T>
struct FrameParams {
  std::vector<T> betas;       // model.num_betas body-shape coefficients
  std::vector<T> expression;  // model.num_expression coefficients
  std::array<T, 3> global_orient{};
  std::array<T, kBodyPose> body_pose{};
  std::array<T, 3> jaw{};
  std::array<T, 3> left_eye{};
  std::array<T, 3> right_eye{};
  std::array<T, kHandPose> left_hand{};  // absolute axis-angle: hand mean already added
  std::array<T, kHandPose> right_hand{};
  std::array<T, 3> translation{};

  // All zero, sized for `model`: the rest pose (flat hands) of the mean shape.
  static FrameParams zero(const Model& model) {
    FrameParams p;
    p.betas.assign(size_t(model.num_betas), T(0));
    p.expression.assign(size_t(model.num_expression), T(0));
    p.global_orient.fill(T(0));
    p.body_pose.fill(T(0));
    p.jaw.fill(T(0));
    p.left_eye.fill(T(0));
    p.right_eye.fill(T(0));
    p.left_hand.fill(T(0));
    p.right_hand.fill(T(0));
    p.translation.fill(T(0));
    return p;
  }
};

// The AMASS/BEAT2 `poses` row of a frame.
template <typename T>
std::array<T, kFullPose> to_full_pose(const FrameParams<T>& p) {
  std::array<T, kFullPose> pose;
  auto out = pose.begin();
  out = std::copy(p.global_orient.begin(), p.global_orient.end(), out);
  out = std::copy(p.body_pose.begin(), p.body_pose.end(), out);
  out = std::copy(p.jaw.begin(), p.jaw.end(), out);
  out = std::copy(p.left_eye.begin(), p.left_eye.end(), out);
  out = std::copy(p.right_eye.begin(), p.right_eye.end(), out);
  out = std::copy(p.left_hand.begin(), p.left_hand.end(), out);
  std::copy(p.right_hand.begin(), p.right_hand.end(), out);
  return pose;
}

// Sets every rotation of `p` from a `poses` row; shape, expression and translation stay.
template <typename T>
void set_full_pose(std::span<const T> pose, FrameParams<T>& p) {
  if (pose.size() != size_t(kFullPose))
    throw std::invalid_argument("full pose needs " + std::to_string(kFullPose) + " values, got " +
                                std::to_string(pose.size()));
  auto in = pose.begin();
  auto take = [&in](auto& part) {
    std::copy(in, in + part.size(), part.begin());
    in += part.size();
  };
  take(p.global_orient);
  take(p.body_pose);
  take(p.jaw);
  take(p.left_eye);
  take(p.right_eye);
  take(p.left_hand);
  take(p.right_hand);
}

// A hand pose from PCA coefficients: sum_k coeffs[k] * component_k, plus the model's mean
// hand unless flat_hand_mean (as smplx's use_pca=True). At most 45 coefficients.
template <typename T>
std::array<T, kHandPose> hand_pose_from_pca(const Model& model, Side side,
                                            std::span<const T> coeffs, bool flat_hand_mean) {
  if (coeffs.size() > size_t(kHandPose))
    throw std::invalid_argument("at most 45 hand PCA coefficients, got " +
                                std::to_string(coeffs.size()));
  const auto& components = model.hand_components[int(side)];
  const auto& mean = model.hand_mean[int(side)];
  std::array<T, kHandPose> pose;
  for (int i = 0; i < kHandPose; ++i) pose[i] = flat_hand_mean ? T(0) : T(mean[i]);
  for (size_t k = 0; k < coeffs.size(); ++k)
    for (int i = 0; i < kHandPose; ++i) pose[i] += coeffs[k] * components[k * kHandPose + i];
  return pose;
}

// A full axis-angle hand pose given relative to the mean (smplx's use_pca=False with
// flat_hand_mean=False adds the mean; with flat_hand_mean=True it is already absolute).
template <typename T>
std::array<T, kHandPose> hand_pose_absolute(const Model& model, Side side, std::span<const T> pose,
                                            bool flat_hand_mean) {
  if (pose.size() != size_t(kHandPose))
    throw std::invalid_argument("hand pose needs 45 values, got " + std::to_string(pose.size()));
  std::array<T, kHandPose> out;
  for (int i = 0; i < kHandPose; ++i)
    out[i] = flat_hand_mean ? pose[i] : pose[i] + T(model.hand_mean[int(side)][i]);
  return out;
}

}  // namespace vkg::body
