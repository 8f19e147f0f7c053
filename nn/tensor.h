#pragma once
// A float32 tensor on the device: a view of `numel()` elements of a buffer, starting at an
// element offset, with a PyTorch-order shape (N x C x H x W, N x C x T, ...), contiguous.
// range() is the bytes the view covers: a kernel binds just those (nn/ops/launch.h) and
// reaches the elements from its binding's start.
#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/buffer.h"
#include "runtime/recorder.h"

namespace vkg::nn {

struct Tensor {
  const Buffer* buffer = nullptr;
  uint32_t offset = 0;  // elements
  std::vector<uint32_t> shape;

  Tensor() = default;
  // Throws when the view does not lie inside the buffer, counted without wrap-around: a
  // shape whose product overflows, or an end past the 32-bit element indices kernels use.
  Tensor(const Buffer& b, std::vector<uint32_t> s, uint32_t element_offset = 0)
      : buffer(&b), offset(element_offset), shape(std::move(s)) {
    uint64_t floats = b.size() / 4, n = count();
    if (offset > floats || n > floats - offset)
      throw std::out_of_range("tensor " + shape_string() + " at offset " + std::to_string(offset) +
                              " overruns a buffer of " + std::to_string(floats) + " floats");
    if (offset + n > UINT32_MAX)
      throw std::out_of_range("tensor " + shape_string() + " at offset " + std::to_string(offset) +
                              " ends past element 2^32 - 1, beyond 32-bit kernel indices");
  }

  uint32_t rank() const { return static_cast<uint32_t>(shape.size()); }
  uint32_t dim(int i) const { return shape.at(i < 0 ? shape.size() + i : i); }
  // Below 2^32 for every constructed tensor (the constructor checks).
  uint32_t numel() const { return static_cast<uint32_t>(count()); }
  BufferRange range() const { return {*buffer, uint64_t(offset) * 4, uint64_t(numel()) * 4}; }
  // The same elements with another shape of equal size (PyTorch view/reshape).
  Tensor view(std::vector<uint32_t> new_shape) const {
    Tensor t = *this;
    t.shape = std::move(new_shape);
    if (t.count() != count())
      throw std::invalid_argument("view: " + t.shape_string() + " does not match " +
                                  shape_string());
    return t;
  }
  // The product of the dimensions, saturating at UINT64_MAX instead of wrapping.
  uint64_t count() const {
    if (std::find(shape.begin(), shape.end(), 0u) != shape.end()) return 0;
    uint64_t n = 1;
    for (uint32_t d : shape)
      if (__builtin_mul_overflow(n, uint64_t(d), &n)) return UINT64_MAX;
    return n;
  }
  std::string shape_string() const {
    std::string s = "[";
    for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + "]";
  }
};

// Throws "<op>: <name> has shape [..], expected [..]".
inline void expect_shape(const char* op, const char* name, const Tensor& t,
                         const std::vector<uint32_t>& want) {
  if (t.shape != want) {
    Tensor w;
    w.shape = want;
    throw std::invalid_argument(std::string(op) + ": " + name + " has shape " + t.shape_string() +
                                ", expected " + w.shape_string());
  }
}

}  // namespace vkg::nn
