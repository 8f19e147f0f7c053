#pragma once
// Test inputs placed inside larger device buffers at odd element offsets, so that every
// kernel is exercised with non-zero tensor offsets and neighbours it must not touch: the
// neighbours are guards (kGuard), checked when the Placed is released. The default offset,
// 7, puts the tensor 3 floats past the 16-byte binding start at float 4: both the
// descriptor offset and the element offset inside the binding are non-zero.
#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "conformance/conformance.h"
#include "nn/tensor.h"
#include "runtime/buffer.h"

namespace vkg::conformance {

inline std::string shape_name(std::span<const uint32_t> shape) {
  std::string s;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += 'x';
    s += std::to_string(shape[i]);
  }
  return s;
}

class Placed {
 public:
  Placed(Device& device, std::span<const float> values, std::vector<uint32_t> shape,
         uint32_t offset = 7, uint32_t after = 5)
      : offset_(offset), count_(static_cast<uint32_t>(values.size())), shape_(std::move(shape)) {
    std::vector<float> all(offset + values.size() + after, kGuard);
    std::copy(values.begin(), values.end(), all.begin() + offset);
    buffer_ = Buffer::of<float>(device, all);
  }
  ~Placed() {
    check_guards(buffer_, offset_, offset_ + count_, "a " + shape_name(shape_) + " tensor");
  }
  Placed(const Placed&) = delete;
  Placed& operator=(const Placed&) = delete;

  nn::Tensor tensor() const { return nn::Tensor(buffer_, shape_, offset_); }
  // Overwrites values from element `at` of the tensor (as a step writes its batch).
  void write(std::span<const float> values, uint32_t at = 0) {
    buffer_.upload(values, uint64_t(offset_ + at) * 4);
  }
  std::vector<float> read() const {
    std::vector<float> all = buffer_.download<float>();
    return std::vector<float>(all.begin() + offset_, all.begin() + offset_ + count_);
  }

 private:
  uint32_t offset_, count_;
  std::vector<uint32_t> shape_;
  Buffer buffer_;
};

}  // namespace vkg::conformance
