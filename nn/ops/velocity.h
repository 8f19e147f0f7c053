#pragma once
// Frame-to-frame velocity along the last axis of N x C x T (the discriminator's input
// beside the parameters): v[..., t] = x[..., t] - x[..., t - 1], v[..., 0] = 0.
#include "nn/tensor.h"

namespace vkg::nn {

// x and v: N x C x T (any rank >= 1; the last axis is time).
void record_velocity(Recording& rec, const Tensor& x, const Tensor& v);
// dx (=|+=) the transpose of the difference applied to dv.
void record_velocity_backward(Recording& rec, const Tensor& dv, const Tensor& dx,
                              bool accumulate = false);

}  // namespace vkg::nn
