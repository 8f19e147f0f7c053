#pragma once
// Training losses with mean reduction. Each records one dispatch (the discriminator's two)
// that writes the loss value to `value` (a tensor of one element, unweighted, for logging)
// and ADDS weight * d(value)/d(pred) to `grad` (pred's shape), so that several losses and
// the backward passes after them accumulate into the zeroed flat gradient buffer. The sum
// is reduced in fixed stretches (one workgroup each, split for large losses) and a
// fixed-order final sum: deterministic from run to run.
#include "nn/tensor.h"

namespace vkg::nn {

// mean |pred - target| over all elements (torch.nn.L1Loss); the gradient at a zero
// difference is 0, as torch's sign().
void record_l1_loss(Recording& rec, const Tensor& pred, const Tensor& target, const Tensor& value,
                    const Tensor& grad, float weight = 1.0f);
// mean (pred - target)^2 (torch.nn.MSELoss).
void record_mse_loss(Recording& rec, const Tensor& pred, const Tensor& target, const Tensor& value,
                     const Tensor& grad, float weight = 1.0f);
// Frame-to-frame velocity L1 on N x C x T (T >= 2), with D(a)[t] = a[t + 1] - a[t]:
// mean over N * C * (T - 1) of |D(pred) - D(target)|.
void record_velocity_l1_loss(Recording& rec, const Tensor& pred, const Tensor& target,
                             const Tensor& value, const Tensor& grad, float weight = 1.0f);
// First-frame L1: pred N x C x T, target N x C; mean over N * C of |pred[:, :, 0] - target|.
void record_first_frame_l1_loss(Recording& rec, const Tensor& pred, const Tensor& target,
                                const Tensor& value, const Tensor& grad, float weight = 1.0f);

// Least-squares GAN losses (Mao et al.), in the pix2pix / CycleGAN convention (their
// GANLoss with gan_mode "lsgan" is an MSE against a target of 1 or 0):
//   generator:      mean((D(fake) - 1)^2)
//   discriminator:  0.5 * (mean((D(real) - 1)^2) + mean(D(fake)^2))
// The discriminator loss is halved, as pix2pix does to slow D's learning relative to G's;
// the generator loss is not.
void record_lsgan_generator_loss(Recording& rec, const Tensor& d_fake, const Tensor& value,
                                 const Tensor& grad_fake, float weight = 1.0f);
void record_lsgan_discriminator_loss(Recording& rec, const Tensor& d_real, const Tensor& d_fake,
                                     const Tensor& value, const Tensor& grad_real,
                                     const Tensor& grad_fake, float weight = 1.0f);

}  // namespace vkg::nn
