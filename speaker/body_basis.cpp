#include "speaker/body_basis.h"

#include <Eigen/Dense>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace vkg::speaker {

double BodyBasis::variance_kept() const {
  const double total = std::accumulate(variances.begin(), variances.end(), 0.0);
  if (total <= 0) return 1.0;
  return std::accumulate(variances.begin(), variances.begin() + dims(), 0.0) / total;
}

void BodyBasis::encode(std::span<const double> body, std::span<double> latent) const {
  if (body.size() != size_t(kBodyValues) || latent.size() != size_t(dims()))
    throw std::invalid_argument("BodyBasis::encode: sizes " + std::to_string(body.size()) + ", " +
                                std::to_string(latent.size()));
  for (int k = 0; k < dims(); ++k) {
    double sum = 0;
    for (int i = 0; i < kBodyValues; ++i)
      sum += components[size_t(k) * kBodyValues + i] * (body[i] - mean[i]);
    latent[k] = sum;
  }
}

void BodyBasis::decode(std::span<const double> latent, std::span<double> body) const {
  if (body.size() != size_t(kBodyValues) || latent.size() != size_t(dims()))
    throw std::invalid_argument("BodyBasis::decode: sizes " + std::to_string(latent.size()) + ", " +
                                std::to_string(body.size()));
  for (int i = 0; i < kBodyValues; ++i) body[i] = mean[i];
  for (int k = 0; k < dims(); ++k)
    for (int i = 0; i < kBodyValues; ++i)
      body[i] += latent[k] * components[size_t(k) * kBodyValues + i];
}

BodyBasis fit_body_basis(std::span<const double> frames, int dims) {
  if (frames.empty() || frames.size() % kBodyValues != 0)
    throw std::invalid_argument("fit_body_basis: need N x 63 values, got " +
                                std::to_string(frames.size()));
  if (dims < 1 || dims > kBodyValues)
    throw std::invalid_argument("fit_body_basis: dims must be in [1, 63]");
  const Eigen::Index n = Eigen::Index(frames.size() / kBodyValues);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kBodyValues, Eigen::RowMajor>> x(
      frames.data(), n, kBodyValues);
  const Eigen::Matrix<double, 1, kBodyValues> mean = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - mean;
  const Eigen::MatrixXd covariance = centred.transpose() * centred / double(n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("fit_body_basis: the eigen decomposition failed");

  BodyBasis basis;
  basis.mean.assign(mean.data(), mean.data() + kBodyValues);
  // Eigen sorts ascending; the basis wants the largest first.
  for (int k = kBodyValues - 1; k >= 0; --k)
    basis.variances.push_back(std::max(0.0, solver.eigenvalues()[k]));
  for (int k = 0; k < dims; ++k) {
    Eigen::VectorXd v = solver.eigenvectors().col(kBodyValues - 1 - k);
    Eigen::Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    if (v[largest] < 0) v = -v;
    basis.components.insert(basis.components.end(), v.data(), v.data() + kBodyValues);
  }
  return basis;
}

}  // namespace vkg::speaker
