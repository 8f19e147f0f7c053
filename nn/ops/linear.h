#pragma once
// Linear (PyTorch nn.Linear): y = x w^T + bias with x N x I, weight O x I, bias O, y N x O.
// It runs on the convolution kernels as a 1 x 1 convolution over N samples of one
// position, so it shares their GEMM tile, determinism and accumulation rules: dw and db
// accumulate, dx is written or (accumulate) added to.
#include "nn/ops/conv.h"
#include "nn/tensor.h"

namespace vkg::nn {

// A linear layer has no geometry: its params are the kernel choices of its convolution.
struct LinearParams {
  KernelChoices kernels;
};

void record_linear(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const LinearParams& params = {}, bool accumulate = false);
// With the epilogue of nn/ops/conv.h (activation; the BatchNorm would see N x O as N x O x 1).
void record_linear(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const LinearParams& params,
                   const Epilogue<BatchNormTensors>& epilogue);
void record_linear_backward_data(Recording& rec, const Tensor& dy, const Tensor& w,
                                 const Tensor& dx, const LinearParams& params = {},
                                 bool accumulate = false);
void record_linear_backward_weight(Recording& rec, const Tensor& x, const Tensor& dy,
                                   const Tensor& dw, const Tensor& db,
                                   const LinearParams& params = {});

}  // namespace vkg::nn
