#pragma once
// CPU references for nn/ops/batchnorm.h, in double. x is N x C x S (S the product of the
// spatial axes), PyTorch layout.
#include <cstdint>
#include <span>
#include <vector>

namespace vkg::nn::reference {

struct BatchNormShape {
  uint32_t batch = 1, channels = 1, spatial = 1;
  size_t size() const { return size_t(batch) * channels * spatial; }
};

struct BatchNormTrainResult {
  std::vector<double> y;
  std::vector<double> saved;  // batch means, then 1 / sqrt(biased var + eps)
  std::vector<double> running_mean, running_var;
};

BatchNormTrainResult batchnorm_train(std::span<const double> x, const BatchNormShape& shape,
                                     std::span<const double> gamma, std::span<const double> beta,
                                     std::span<const double> running_mean,
                                     std::span<const double> running_var, double momentum = 0.1,
                                     double eps = 1e-5);
std::vector<double> batchnorm_eval(std::span<const double> x, const BatchNormShape& shape,
                                   std::span<const double> gamma, std::span<const double> beta,
                                   std::span<const double> running_mean,
                                   std::span<const double> running_var, double eps = 1e-5);

struct BatchNormGrads {
  std::vector<double> dx, dgamma, dbeta;
};
// Training-mode backward (through the batch statistics, recomputed from x).
BatchNormGrads batchnorm_backward(std::span<const double> x, std::span<const double> dy,
                                  const BatchNormShape& shape, std::span<const double> gamma,
                                  double eps = 1e-5);

}  // namespace vkg::nn::reference
