#pragma once
// Convolutions with PyTorch semantics and layouts, forward and backward, as implicit GEMMs
// on the GEMM register tile (shaders/conv*.comp):
//   Conv2d           x N x C x H x W, weight O x C x kH x kW, bias O -> y N x O x OH x OW
//   Conv1d           x N x C x T,     weight O x C x k,       bias O -> y N x O x T_out
//   ConvTranspose1d  x N x I x L,     weight I x O x k,       bias O -> y N x O x L_out
// A bias Tensor with no buffer means "no bias". Backward passes take dy (the gradient of
// y) and ACCUMULATE into dw and db (gradients live in one buffer zeroed once per step);
// dx is written, or added to when `accumulate` is set. Nothing uses float atomics: the
// reductions over batch and time run in a fixed order, inside one invocation, or for few
// outputs over long reductions in fixed splits summed in order (nn/ops/reduce.h).
// A transposed conv (or backward-data pass) whose input is narrower than the kernel, such as
// audio.c3's backward-data, runs as a plain GEMM into a scratch buffer of the Recording
// (N x O x kH x kW x H x W floats of the transposed conv's terms) and a col2im pass.
#include "nn/ops/batchnorm.h"
#include "nn/ops/kernel_choices.h"
#include "nn/tensor.h"

namespace vkg::nn {

// Zero padding per side (PyTorch pads time in audio.c3 by (1, 2)). Each op's `kernels` apply
// to its forward and backward passes alike.
struct Conv2dParams {
  uint32_t stride_h = 1, stride_w = 1;
  uint32_t pad_top = 0, pad_bottom = 0, pad_left = 0, pad_right = 0;
  KernelChoices kernels;
};

struct Conv1dParams {
  uint32_t stride = 1;
  uint32_t pad_left = 0, pad_right = 0;  // PyTorch's padding=p is (p, p)
  KernelChoices kernels;
};

struct ConvTranspose1dParams {
  uint32_t stride = 1;
  uint32_t padding = 0;
  KernelChoices kernels;
};

// floor((length + pad_lo + pad_hi - kernel) / stride) + 1; throws when the kernel does not
// fit the padded input.
uint32_t conv_output_size(uint32_t length, uint32_t kernel, uint32_t stride, uint32_t pad_lo,
                          uint32_t pad_hi);
// (length - 1) * stride - 2 * padding + kernel (output_padding 0); throws when not positive.
uint32_t conv_transpose_output_size(uint32_t length, uint32_t kernel, uint32_t stride,
                                    uint32_t padding);

// The epilogue: what a weighted op (a convolution, Linear) applies after its matmul, in the
// network table's order: LeakyReLU with `slope` (0: ReLU), then, when `bn` is given,
// BatchNorm, each output channel one BatchNorm channel. `Norm` is the BatchNorm's form. The
// ops here take its tensors and fuse the epilogue into the kernel, for inference: each output
// goes through it before it is stored, with the running statistics and PyTorch's eps
// (BatchNormOptions), the same values as the separate ops (eltwise.h, batchnorm.h) in one
// pass. The layers (nn/layers.h) take the BatchNorm layer, which a training graph records as
// an op of its own, since its backward needs each intermediate value.
template <class Norm>
struct Epilogue {
  float slope = 0.2f;
  const Norm* bn = nullptr;
};

void record_conv2d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const Conv2dParams& params, bool accumulate = false);
void record_conv2d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const Conv2dParams& params,
                   const Epilogue<BatchNormTensors>& epilogue);
void record_conv2d_backward_data(Recording& rec, const Tensor& dy, const Tensor& w,
                                 const Tensor& dx, const Conv2dParams& params,
                                 bool accumulate = false);
// dw += dL/dw, db += dL/db (db may have no buffer: no bias).
void record_conv2d_backward_weight(Recording& rec, const Tensor& x, const Tensor& dy,
                                   const Tensor& dw, const Tensor& db, const Conv2dParams& params);

void record_conv1d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const Conv1dParams& params, bool accumulate = false);
void record_conv1d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const Conv1dParams& params,
                   const Epilogue<BatchNormTensors>& epilogue);
void record_conv1d_backward_data(Recording& rec, const Tensor& dy, const Tensor& w,
                                 const Tensor& dx, const Conv1dParams& params,
                                 bool accumulate = false);
void record_conv1d_backward_weight(Recording& rec, const Tensor& x, const Tensor& dy,
                                   const Tensor& dw, const Tensor& db, const Conv1dParams& params);

void record_conv_transpose1d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                             const Tensor& y, const ConvTranspose1dParams& params,
                             bool accumulate = false);
// With an epilogue, as above; not for an input narrower than the kernel's taps per stride
// (the GEMM-and-col2im path), which throws.
void record_conv_transpose1d(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                             const Tensor& y, const ConvTranspose1dParams& params,
                             const Epilogue<BatchNormTensors>& epilogue);
void record_conv_transpose1d_backward_data(Recording& rec, const Tensor& dy, const Tensor& w,
                                           const Tensor& dx, const ConvTranspose1dParams& params,
                                           bool accumulate = false);
void record_conv_transpose1d_backward_weight(Recording& rec, const Tensor& x, const Tensor& dy,
                                             const Tensor& dw, const Tensor& db,
                                             const ConvTranspose1dParams& params);

// The register tile conv.comp (a Conv1d's direct forward) and conv_transpose.comp (a
// ConvTranspose1d's forward) record these tensors with on this device: the planner's, with
// what the kernels' row windows change (for tests and bench; conv.cpp says why).
GemmTile conv1d_tile(const Device& device, const Tensor& x, const Tensor& w, const Tensor& y,
                     const Conv1dParams& params);
GemmTile conv_transpose1d_tile(const Device& device, const Tensor& x, const Tensor& w,
                               const Tensor& y, const ConvTranspose1dParams& params);

// db += sum over n and t of dy (N x O x T, or N x O for a linear layer), split as `kernels`
// decides.
void record_bias_backward(Recording& rec, const Tensor& dy, const Tensor& db,
                          const KernelChoices& kernels = {});

}  // namespace vkg::nn
