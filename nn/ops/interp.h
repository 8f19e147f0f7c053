#pragma once
// Linear interpolation along time, F.interpolate(x, size=T_out, mode="linear",
// align_corners=False) on x of N x C x T_in: output t reads the source position
// max((t + 0.5) * T_in / T_out - 0.5, 0) between its two neighbours. Any sizes, up or
// down.
#include "nn/tensor.h"

namespace vkg::nn {

// x: N x C x T_in, y: N x C x T_out.
void record_interpolate_linear(Recording& rec, const Tensor& x, const Tensor& y);
// dy: N x C x T_out, dx: N x C x T_in, written (or added when accumulate). A gather over
// the outputs that read each input: deterministic, no atomics.
void record_interpolate_linear_backward(Recording& rec, const Tensor& dy, const Tensor& dx,
                                        bool accumulate = false);

}  // namespace vkg::nn
