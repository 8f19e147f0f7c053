#include "nn/reference/batchnorm.h"

#include <cmath>

namespace vkg::nn::reference {
namespace {

size_t at(const BatchNormShape& s, uint32_t n, uint32_t c, uint32_t i) {
  return (size_t(n) * s.channels + c) * s.spatial + i;
}

struct Stats {
  double mean, var;  // var biased
};

Stats stats(std::span<const double> x, const BatchNormShape& s, uint32_t c) {
  double count = double(s.batch) * s.spatial, sum = 0, sq = 0;
  for (uint32_t n = 0; n < s.batch; ++n)
    for (uint32_t i = 0; i < s.spatial; ++i) sum += x[at(s, n, c, i)];
  double mean = sum / count;
  for (uint32_t n = 0; n < s.batch; ++n)
    for (uint32_t i = 0; i < s.spatial; ++i) sq += std::pow(x[at(s, n, c, i)] - mean, 2);
  return {mean, sq / count};
}

void normalise(std::span<const double> x, const BatchNormShape& s, uint32_t c, double mean,
               double invstd, double gamma, double beta, std::vector<double>& y) {
  for (uint32_t n = 0; n < s.batch; ++n)
    for (uint32_t i = 0; i < s.spatial; ++i) {
      size_t k = at(s, n, c, i);
      y[k] = (x[k] - mean) * invstd * gamma + beta;
    }
}

}  // namespace

BatchNormTrainResult batchnorm_train(std::span<const double> x, const BatchNormShape& shape,
                                     std::span<const double> gamma, std::span<const double> beta,
                                     std::span<const double> running_mean,
                                     std::span<const double> running_var, double momentum,
                                     double eps) {
  BatchNormTrainResult r;
  uint32_t channels = shape.channels;
  r.y.resize(shape.size());
  r.saved.resize(2 * channels);
  r.running_mean.resize(channels);
  r.running_var.resize(channels);
  double count = double(shape.batch) * shape.spatial;
  for (uint32_t c = 0; c < channels; ++c) {
    Stats st = stats(x, shape, c);
    double invstd = 1.0 / std::sqrt(st.var + eps);
    normalise(x, shape, c, st.mean, invstd, gamma[c], beta[c], r.y);
    r.saved[c] = st.mean;
    r.saved[channels + c] = invstd;
    r.running_mean[c] = (1 - momentum) * running_mean[c] + momentum * st.mean;
    r.running_var[c] = (1 - momentum) * running_var[c] + momentum * st.var * count / (count - 1);
  }
  return r;
}

std::vector<double> batchnorm_eval(std::span<const double> x, const BatchNormShape& shape,
                                   std::span<const double> gamma, std::span<const double> beta,
                                   std::span<const double> running_mean,
                                   std::span<const double> running_var, double eps) {
  std::vector<double> y(shape.size());
  for (uint32_t c = 0; c < shape.channels; ++c)
    normalise(x, shape, c, running_mean[c], 1.0 / std::sqrt(running_var[c] + eps), gamma[c],
              beta[c], y);
  return y;
}

BatchNormGrads batchnorm_backward(std::span<const double> x, std::span<const double> dy,
                                  const BatchNormShape& shape, std::span<const double> gamma,
                                  double eps) {
  BatchNormGrads g;
  g.dx.resize(shape.size());
  g.dgamma.assign(shape.channels, 0.0);
  g.dbeta.assign(shape.channels, 0.0);
  double count = double(shape.batch) * shape.spatial;
  for (uint32_t c = 0; c < shape.channels; ++c) {
    Stats st = stats(x, shape, c);
    double invstd = 1.0 / std::sqrt(st.var + eps);
    for (uint32_t n = 0; n < shape.batch; ++n)
      for (uint32_t i = 0; i < shape.spatial; ++i) {
        size_t k = at(shape, n, c, i);
        g.dbeta[c] += dy[k];
        g.dgamma[c] += dy[k] * (x[k] - st.mean) * invstd;
      }
    for (uint32_t n = 0; n < shape.batch; ++n)
      for (uint32_t i = 0; i < shape.spatial; ++i) {
        size_t k = at(shape, n, c, i);
        double xhat = (x[k] - st.mean) * invstd;
        g.dx[k] = gamma[c] * invstd * (dy[k] - g.dbeta[c] / count - xhat * g.dgamma[c] / count);
      }
  }
  return g;
}

}  // namespace vkg::nn::reference
