#include "nn/reference/loss.h"

#include <cmath>

namespace vkg::nn::reference {
namespace {

double sign(double v) {
  return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0;
}

// mean (pred - constant)^2 and its gradient, both times `scale`.
LossResult reference_squared_to(std::span<const double> pred, double constant, double scale) {
  LossResult r;
  r.grad.resize(pred.size());
  double n = double(pred.size());
  for (size_t i = 0; i < pred.size(); ++i) {
    double d = pred[i] - constant;
    r.value += scale * d * d / n;
    r.grad[i] = scale * 2 * d / n;
  }
  return r;
}

}  // namespace

LossResult l1_loss(std::span<const double> pred, std::span<const double> target) {
  LossResult r;
  r.grad.resize(pred.size());
  double n = double(pred.size());
  for (size_t i = 0; i < pred.size(); ++i) {
    double d = pred[i] - target[i];
    r.value += std::abs(d) / n;
    r.grad[i] = sign(d) / n;
  }
  return r;
}

LossResult mse_loss(std::span<const double> pred, std::span<const double> target) {
  LossResult r;
  r.grad.resize(pred.size());
  double n = double(pred.size());
  for (size_t i = 0; i < pred.size(); ++i) {
    double d = pred[i] - target[i];
    r.value += d * d / n;
    r.grad[i] = 2 * d / n;
  }
  return r;
}

LossResult velocity_l1_loss(std::span<const double> pred, std::span<const double> target,
                            uint32_t time) {
  LossResult r;
  r.grad.assign(pred.size(), 0.0);
  size_t rows = pred.size() / time;
  double n = double(rows) * (time - 1);
  for (size_t row = 0; row < rows; ++row)
    for (uint32_t t = 0; t + 1 < time; ++t) {
      size_t i = row * time + t;
      double v = (pred[i + 1] - pred[i]) - (target[i + 1] - target[i]);
      r.value += std::abs(v) / n;
      r.grad[i + 1] += sign(v) / n;
      r.grad[i] -= sign(v) / n;
    }
  return r;
}

LossResult first_frame_l1_loss(std::span<const double> pred, std::span<const double> target,
                               uint32_t time) {
  LossResult r;
  r.grad.assign(pred.size(), 0.0);
  double n = double(target.size());
  for (size_t row = 0; row < target.size(); ++row) {
    double d = pred[row * time] - target[row];
    r.value += std::abs(d) / n;
    r.grad[row * time] = sign(d) / n;
  }
  return r;
}

LossResult lsgan_generator_loss(std::span<const double> d_fake) {
  return reference_squared_to(d_fake, 1.0, 1.0);
}

DiscriminatorLossResult lsgan_discriminator_loss(std::span<const double> d_real,
                                                 std::span<const double> d_fake) {
  LossResult real = reference_squared_to(d_real, 1.0, 0.5),
             fake = reference_squared_to(d_fake, 0.0, 0.5);
  return {real.value + fake.value, std::move(real.grad), std::move(fake.grad)};
}

}  // namespace vkg::nn::reference
