#pragma once
// The body latent: a linear basis (PCA) of a speaker's 21 body joint rotations, the 63
// axis-angle values of poses[3:66], fitted on the training frames. Encoding projects onto the
// leading components; decoding is mean + components^T latent, exact for motion inside the
// span and the least-squares nearest pose otherwise.
#include <span>
#include <vector>

namespace vkg::speaker {

inline constexpr int kBodyValues = 63;

struct BodyBasis {
  std::vector<double> mean;        // 63
  std::vector<double> components;  // dims x 63, row k = component k; rows orthonormal
  std::vector<double> variances;   // the 63 eigenvalues of the covariance, descending

  int dims() const { return int(components.size() / kBodyValues); }
  // Fraction of the training frames' variance the kept components explain (1 if none).
  double variance_kept() const;
  void encode(std::span<const double> body, std::span<double> latent) const;
  void decode(std::span<const double> latent, std::span<double> body) const;
};

// `frames` is N x 63. Components are sorted by variance and signed so that their largest
// entry is positive, so that the same frames always give the same basis.
BodyBasis fit_body_basis(std::span<const double> frames, int dims);

}  // namespace vkg::speaker
