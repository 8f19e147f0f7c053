#pragma once
// Conv1d with 3 taps, stride 1 and padding 1 (the decoders' layers) by Winograd's F(4, 3):
// transforms around one batched GEMM of the runtime (shaders/winograd.comp has the algebra),
// half a direct convolution's multiplies, for the forward pass and both gradients.
// record_conv1d, record_conv1d_backward_data and record_conv1d_backward_weight take this
// path by themselves where it pays; the functions here are the path itself.
#include "nn/ops/conv.h"
#include "nn/tensor.h"
#include "runtime/recorder.h"

namespace vkg::nn {

// Whether a Conv1d from `in` (N x C_in x T) to `out` (N x C_out x T) with `taps` and `params`
// takes the Winograd path on this device: 3 taps, stride 1, padding 1, T a multiple of 16,
// both tensors starting on multiples of four floats (the transforms move four tiles of four
// frames at a time), and, unless params.kernels decides, a CPU driver with a layer big enough
// that the GEMM outweighs the transforms. For a gradient, `in` and `out` are the tensors the
// transforms read and write (dy and dx, or x and dy).
bool winograd_applies(const Device& device, uint32_t taps, const Conv1dParams& params,
                      const Tensor& in, const Tensor& out);

// y (+)= conv1d(x, w) + bias for x N x C_in x T, w C_out x C_in x 3, y N x C_out x T, padding
// 1. With `flipped`, w is C_in x C_out x 3 and the kernel applied is its transpose with the
// taps reversed: dx = conv1d_backward_data(dy, w) of a stride-1, padding-1 layer. Shapes
// are the caller's to check.
void record_conv1d_winograd(Recording& rec, const char* op, const Tensor& x, const Tensor& w,
                            const Tensor& bias, const Tensor& y, bool flipped, bool accumulate);

// dw += conv1d_backward_weight(x, dy) of a stride-1, padding-1 layer with 3 taps (x N x C_in
// x T, dy N x C_out x T, dw C_out x C_in x 3), by the transposed F(4, 3). The bias gradient
// is not part of it.
void record_conv1d_winograd_weight_grad(Recording& rec, const char* op, const Tensor& x,
                                        const Tensor& dy, const Tensor& dw);

}  // namespace vkg::nn
