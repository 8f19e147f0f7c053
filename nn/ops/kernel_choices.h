#pragma once
// Which kernels the ops record where the device would otherwise decide (ncnn's Option, with
// its use_winograd_convolution). Each choice left empty is the device's own; a choice only
// exists to be forced, since the device decides by its type (a CPU driver would never run the
// GPU's tile or split a BatchNorm), and tests, benchmarks and the conformance suite run every
// path on any device. It is a value, not a process-wide setting: a Graph carries one for the
// layers it records (nn/graph.h), an op takes one in its params or options, so two graphs or
// two calls in one process may record different kernels.
#include <cstdint>
#include <optional>

#include "runtime/gemm.h"

namespace vkg::nn {

struct KernelChoices {
  // The GEMM tile of every convolution kernel (and of Linear, a 1 x 1 convolution),
  // instead of plan_gemm_tile's for this device.
  std::optional<GemmTile> conv_tile;
  // Conv1d layers of the Winograd geometry (nn/ops/winograd.h): F(4, 3) when true, the direct
  // kernels when false, whatever the device and size.
  std::optional<bool> winograd;
  // The stretches of every split reduction of a weighted op or BatchNorm (nn/ops/reduce.h):
  // 1 = unsplit; at most the terms.
  std::optional<uint32_t> reduction_splits;
};

}  // namespace vkg::nn
