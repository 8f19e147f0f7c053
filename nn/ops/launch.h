#pragma once
// Workgroup counts for the grid-stride elementwise kernels (local size 256): enough groups
// to cover `count` once, capped so a huge tensor loops instead of launching millions.
#include <algorithm>
#include <cstdint>

#include "runtime/recorder.h"

namespace vkg::nn {

inline Groups grid_stride_groups(uint64_t count) {
  return {static_cast<uint32_t>(std::clamp<uint64_t>((count + 255) / 256, 1, 1024))};
}

}  // namespace vkg::nn
