#include "speaker/hand_basis.h"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace vkg::speaker {
namespace {

using body::kHandPose;

std::vector<double> pseudo_inverse(const std::vector<double>& components) {
  const Eigen::Index k = Eigen::Index(components.size() / kHandPose);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> rows(
      components.data(), k, kHandPose);
  // pose - mean = rows^T c, so c = pinv(rows^T) (pose - mean), a k x 45 matrix.
  const Eigen::MatrixXd a = rows.transpose();
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> p =
      a.completeOrthogonalDecomposition().pseudoInverse();
  return std::vector<double>(p.data(), p.data() + p.size());
}

}  // namespace

HandBasis HandBasis::from_model(const body::Model& model, int count) {
  if (count < 1 || count > kHandPose)
    throw std::invalid_argument("hand PCA count must be in [1, 45], got " + std::to_string(count));
  std::array<std::vector<double>, 2> mean, components;
  for (int side = 0; side < 2; ++side) {
    mean[side] = model.hand_mean[side];
    components[side].assign(model.hand_components[side].begin(),
                            model.hand_components[side].begin() + size_t(count) * kHandPose);
  }
  return HandBasis(std::move(mean), std::move(components));
}

HandBasis::HandBasis(std::array<std::vector<double>, 2> mean,
                     std::array<std::vector<double>, 2> components)
    : mean_(std::move(mean)), components_(std::move(components)) {
  for (int side = 0; side < 2; ++side) {
    if (mean_[side].size() != size_t(kHandPose) || components_[side].empty() ||
        components_[side].size() % kHandPose != 0 ||
        components_[side].size() != components_[0].size())
      throw std::invalid_argument("HandBasis: a 45-value mean and count x 45 components per hand");
    projection_[side] = pseudo_inverse(components_[side]);
  }
}

void HandBasis::encode(body::Side side, std::span<const double> pose,
                       std::span<double> coeffs) const {
  if (pose.size() != size_t(kHandPose) || coeffs.size() != size_t(count()))
    throw std::invalid_argument("HandBasis::encode: sizes");
  const auto& p = projection_[int(side)];
  const auto& m = mean_[int(side)];
  for (int k = 0; k < count(); ++k) {
    double sum = 0;
    for (int i = 0; i < kHandPose; ++i) sum += p[size_t(k) * kHandPose + i] * (pose[i] - m[i]);
    coeffs[k] = sum;
  }
}

void HandBasis::decode(body::Side side, std::span<const double> coeffs,
                       std::span<double> pose) const {
  if (pose.size() != size_t(kHandPose) || coeffs.size() != size_t(count()))
    throw std::invalid_argument("HandBasis::decode: sizes");
  const auto& c = components_[int(side)];
  const auto& m = mean_[int(side)];
  for (int i = 0; i < kHandPose; ++i) pose[i] = m[i];
  for (int k = 0; k < count(); ++k)
    for (int i = 0; i < kHandPose; ++i) pose[i] += coeffs[k] * c[size_t(k) * kHandPose + i];
}

}  // namespace vkg::speaker
