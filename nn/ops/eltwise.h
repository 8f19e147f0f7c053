#pragma once
// Elementwise activations: LeakyReLU (ReLU with slope 0), forward and backward, over any
// shape (x, y, dy, dx of equal element count).
#include "nn/tensor.h"

namespace vkg::nn {

void record_leaky_relu(Recording& rec, const Tensor& x, const Tensor& y, float slope);
// dx (=|+=) dy * (x > 0 ? 1 : slope).
void record_leaky_relu_backward(Recording& rec, const Tensor& x, const Tensor& dy, const Tensor& dx,
                                float slope, bool accumulate = false);

}  // namespace vkg::nn
