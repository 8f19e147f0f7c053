#include "nn/reference/optimizer.h"

#include <cmath>

namespace vkg::nn::reference {

void adam_step(std::span<double> params, std::span<const double> grads, std::span<double> m,
               std::span<double> v, uint32_t step, const AdamOptions& o) {
  double b1 = o.beta1, b2 = o.beta2;
  double bc1 = 1 - std::pow(b1, step), bc2 = 1 - std::pow(b2, step);
  for (size_t i = 0; i < params.size(); ++i) {
    double g = grads[i] + o.weight_decay * params[i];
    m[i] = b1 * m[i] + (1 - b1) * g;
    v[i] = b2 * v[i] + (1 - b2) * g * g;
    double m_hat = m[i] / bc1, v_hat = v[i] / bc2;
    params[i] -= o.lr * m_hat / (std::sqrt(v_hat) + o.eps);
  }
}

void sgd_step(std::span<double> params, std::span<const double> grads, std::span<double> buffer,
              uint32_t step, const SgdOptions& o) {
  for (size_t i = 0; i < params.size(); ++i) {
    double g = grads[i] + o.weight_decay * params[i];
    if (o.momentum != 0) {
      buffer[i] = step == 1 ? g : o.momentum * buffer[i] + g;
      g = buffer[i];
    }
    params[i] -= o.lr * g;
  }
}

}  // namespace vkg::nn::reference
