#pragma once
// Hands as PCA coefficients through the body model's own basis (hands_components{l,r},
// hands_mean{l,r}): pose = mean + sum_k c_k component_k, as smplx's use_pca=True with
// flat_hand_mean=False. Motion files hold absolute hand rotations, so encoding subtracts the
// mean and projects by least squares onto the kept components (exact when all 45 are kept or
// the pose lies in their span; the components need not be orthonormal).
#include <array>
#include <span>
#include <vector>

#include "body/model.h"

namespace vkg::speaker {

class HandBasis {
 public:
  HandBasis() = default;
  // The first `count` components of each hand of `model` (1..45).
  static HandBasis from_model(const body::Model& model, int count);
  // From stored arrays (a checkpoint); components are count x 45 per side.
  HandBasis(std::array<std::vector<double>, 2> mean, std::array<std::vector<double>, 2> components);

  int count() const { return int(components_[0].size() / body::kHandPose); }
  const std::vector<double>& mean(body::Side side) const { return mean_[int(side)]; }
  const std::vector<double>& components(body::Side side) const { return components_[int(side)]; }
  void encode(body::Side side, std::span<const double> pose, std::span<double> coeffs) const;
  void decode(body::Side side, std::span<const double> coeffs, std::span<double> pose) const;

 private:
  std::array<std::vector<double>, 2> mean_;
  std::array<std::vector<double>, 2> components_;  // count x 45, row k = component k
  std::array<std::vector<double>, 2> projection_;  // count x 45: the pseudo-inverse
};

}  // namespace vkg::speaker
