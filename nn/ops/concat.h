#pragma once
// Concatenation and split along channels (dim 1) of N x C_i x ... tensors, and repeat
// over time (N x C -> N x C x T, the pose-feature broadcast) with its backward. Reshape
// and view need no kernel: Tensor::view gives the same elements another shape.
#include <vector>

#include "nn/tensor.h"

namespace vkg::nn {

// y = cat(parts, dim=1); one strided copy per part.
void record_concat(Recording& rec, const std::vector<Tensor>& parts, const Tensor& y);
// The inverse, and the backward of concat: parts[i] = y[:, c_i : c_i + C_i], written or
// added when accumulate (so it also serves as concat's backward into existing gradients).
void record_split(Recording& rec, const Tensor& y, const std::vector<Tensor>& parts,
                  bool accumulate = false);

// x: N x C, y: N x C x T with y[n, c, t] = x[n, c].
void record_repeat_time(Recording& rec, const Tensor& x, const Tensor& y);
// dx[n, c] = sum over t of dy[n, c, t], written or added when accumulate.
void record_repeat_time_backward(Recording& rec, const Tensor& dy, const Tensor& dx,
                                 bool accumulate = false);

}  // namespace vkg::nn
