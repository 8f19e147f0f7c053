#include "nn/arena.h"

#include <algorithm>

namespace vkg::nn {

Arena::Arena(Device& device, uint64_t chunk_floats)
    : device_(device), chunk_floats_(chunk_floats) {}

Tensor Arena::allocate(std::vector<uint32_t> shape) {
  uint64_t n = 1;
  for (uint32_t d : shape) n *= d;
  uint64_t padded = (std::max<uint64_t>(n, 1) + 3) / 4 * 4;
  if (padded > chunk_floats_) {
    chunks_.push_back(std::make_unique<Buffer>(device_, padded * 4));
    bytes_ += padded * 4;
    return Tensor(*chunks_.back(), std::move(shape));
  }
  if (!current_ || used_ + padded > chunk_floats_) {
    chunks_.push_back(std::make_unique<Buffer>(device_, chunk_floats_ * 4));
    bytes_ += chunk_floats_ * 4;
    current_ = chunks_.back().get();
    used_ = 0;
  }
  Tensor t(*current_, std::move(shape), static_cast<uint32_t>(used_));
  used_ += padded;
  return t;
}

}  // namespace vkg::nn
