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

// Whether F(4, 3) computes y = conv1d(x, w) with `taps` and `params` here: 3 taps, stride 1,
// padding 1, T a multiple of 16, x and y starting on multiples of four floats (the transforms
// move four tiles of four frames at a time).
bool winograd_geometry(uint32_t taps, const Conv1dParams& params, const Tensor& x, const Tensor& y);

// Whether this device should take the Winograd path for N x C_in x T -> N x C_out x T (the
// geometry already checked): on CPU drivers, for layers big enough that the GEMM dominates
// the transforms. A ForcedWinograd overrides the choice.
bool winograd_pays(const Device& device, uint32_t batch, uint32_t in_channels,
                   uint32_t out_channels, uint32_t frames);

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

// While one lives, every Conv1d of the Winograd geometry takes the Winograd path (`use`) or
// the direct kernels (!use) on any device, as the conformance suite needs. Not thread-safe;
// at most one at a time.
class ForcedWinograd {
 public:
  explicit ForcedWinograd(bool use);
  ~ForcedWinograd();
  ForcedWinograd(const ForcedWinograd&) = delete;
  ForcedWinograd& operator=(const ForcedWinograd&) = delete;
};

}  // namespace vkg::nn
