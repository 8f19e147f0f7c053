#pragma once
// A float32 tensor on the device: a view of `numel()` elements of a buffer, starting at an
// element offset, with a PyTorch-order shape (N x C x H x W, N x C x T, ...), contiguous.
// Kernels index the whole buffer with the offset; range() tells the recorder which bytes
// the view covers.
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
  Tensor(const Buffer& b, std::vector<uint32_t> s, uint32_t element_offset = 0)
      : buffer(&b), offset(element_offset), shape(std::move(s)) {
    if (uint64_t(offset + numel()) * 4 > b.size())
      throw std::out_of_range("tensor " + shape_string() + " at offset " + std::to_string(offset) +
                              " overruns a buffer of " + std::to_string(b.size() / 4) + " floats");
  }

  uint32_t rank() const { return static_cast<uint32_t>(shape.size()); }
  uint32_t dim(int i) const { return shape.at(i < 0 ? shape.size() + i : i); }
  uint32_t numel() const {
    uint64_t n = 1;
    for (uint32_t d : shape) n *= d;
    return static_cast<uint32_t>(n);
  }
  BufferRange range() const { return {*buffer, uint64_t(offset) * 4, uint64_t(numel()) * 4}; }
  // The same elements with another shape of equal size (PyTorch view/reshape).
  Tensor view(std::vector<uint32_t> new_shape) const {
    Tensor t = *this;
    t.shape = std::move(new_shape);
    if (t.numel() != numel())
      throw std::invalid_argument("view: " + t.shape_string() + " does not match " +
                                  shape_string());
    return t;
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
