#pragma once
// The memory of a recorded graph's activations and their gradients: tensors bump-allocated
// from 16 MiB device buffers, each starting 16-byte aligned, never freed while the arena
// lives — a recording made once and replayed every step keeps using the same tensors.
// A tensor larger than a chunk gets a buffer of its own.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "nn/tensor.h"
#include "runtime/buffer.h"

namespace vkg {
class Device;
}

namespace vkg::nn {

class Arena {
 public:
  explicit Arena(Device& device, uint64_t chunk_floats = uint64_t(4) << 20);
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  Tensor allocate(std::vector<uint32_t> shape);
  bool owns(const Tensor& t) const;
  // Host access to a tensor this arena allocated (inputs written before a submit, results
  // read after it); throws for a tensor of another buffer.
  void upload(const Tensor& t, std::span<const float> values);
  std::vector<float> download(const Tensor& t) const;
  // Device bytes held (the chunks' sizes), for the peak-memory report.
  uint64_t bytes() const { return bytes_; }

 private:
  Device& device_;
  uint64_t chunk_floats_;
  std::vector<std::unique_ptr<Buffer>> chunks_;
  uint64_t used_ = 0;  // floats used in the current (last shared) chunk
  Buffer* current_ = nullptr;
  uint64_t bytes_ = 0;

  Buffer& owner(const Tensor& t) const;
};

}  // namespace vkg::nn
