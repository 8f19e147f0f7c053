#pragma once
// CPU references for nn/ops/loss.h, in double: each returns the loss value and its
// gradient with respect to the prediction (unweighted).
#include <cstdint>
#include <span>
#include <vector>

namespace vkg::nn::reference {

struct LossResult {
  double value = 0;
  std::vector<double> grad;
};

LossResult l1_loss(std::span<const double> pred, std::span<const double> target);
LossResult mse_loss(std::span<const double> pred, std::span<const double> target);
// pred, target: rows x time (time >= 2).
LossResult velocity_l1_loss(std::span<const double> pred, std::span<const double> target,
                            uint32_t time);
// pred: rows x time, target: rows.
LossResult first_frame_l1_loss(std::span<const double> pred, std::span<const double> target,
                               uint32_t time);
LossResult lsgan_generator_loss(std::span<const double> d_fake);

struct DiscriminatorLossResult {
  double value = 0;
  std::vector<double> grad_real, grad_fake;
};
DiscriminatorLossResult lsgan_discriminator_loss(std::span<const double> d_real,
                                                 std::span<const double> d_fake);

}  // namespace vkg::nn::reference
