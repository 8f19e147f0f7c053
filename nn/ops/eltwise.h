#pragma once
// Elementwise activations: LeakyReLU (ReLU with slope 0), forward and backward.
#include <cstdint>

#include "runtime/recorder.h"

namespace vkg::nn {

void record_leaky_relu(Recording& rec, BufferRange x, BufferRange y, uint32_t count, float slope);
// dx (=|+=) dy * (x > 0 ? 1 : slope).
void record_leaky_relu_backward(Recording& rec, BufferRange x, BufferRange dy, BufferRange dx,
                                uint32_t count, float slope, bool accumulate = false);

}  // namespace vkg::nn
