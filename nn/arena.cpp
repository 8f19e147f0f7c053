#include "nn/arena.h"

#include <algorithm>
#include <stdexcept>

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

bool Arena::owns(const Tensor& t) const {
  return std::any_of(chunks_.begin(), chunks_.end(),
                     [&](const auto& chunk) { return chunk.get() == t.buffer; });
}

Buffer& Arena::owner(const Tensor& t) const {
  for (const auto& chunk : chunks_)
    if (chunk.get() == t.buffer) return *chunk;
  throw std::invalid_argument("tensor " + t.shape_string() + " is not in this arena");
}

void Arena::upload(const Tensor& t, std::span<const float> values) {
  if (values.size() != t.numel())
    throw std::invalid_argument("upload of " + std::to_string(values.size()) +
                                " floats into a tensor " + t.shape_string());
  owner(t).upload(values.data(), values.size_bytes(), uint64_t(t.offset) * 4);
}

std::vector<float> Arena::download(const Tensor& t) const {
  std::vector<float> out(t.numel());
  owner(t).download(out.data(), out.size() * 4, uint64_t(t.offset) * 4);
  return out;
}

}  // namespace vkg::nn
