#pragma once
// A network's parameters on the device: its registry, and the flat buffers the registry
// lays out — values (trainable prefix, then running statistics) and the gradients of the
// trainable prefix. Layers register into the store as they are built; allocate() then
// seals the layout and creates the buffers. The optimizer's moments live with the optimizer.
#include <memory>
#include <span>
#include <vector>

#include "nn/parameters.h"
#include "nn/tensor.h"
#include "runtime/buffer.h"

namespace vkg {
class Device;
}

namespace vkg::nn {

class ParameterStore {
 public:
  ParameterRegistry& registry() { return registry_; }
  const ParameterRegistry& registry() const { return registry_; }

  // Seals the registry, creates the buffers, writes PyTorch's default initial values
  // (reproducible for `seed`) and zero gradients.
  void allocate(Device& device, uint64_t seed);
  bool allocated() const { return values_ != nullptr; }

  Tensor value(size_t index) const;
  Tensor grad(size_t index) const;  // trainable parameters only
  // Flat views for the optimizer: the trainable prefix of the values, and the gradients.
  Tensor trainable_values() const;
  Tensor grads() const;
  const Buffer& value_buffer() const { return *values_; }
  const Buffer& grad_buffer() const { return *grads_; }

  std::vector<float> download() const;        // the whole value buffer
  std::vector<float> download_grads() const;  // the gradient buffer
  void upload(std::span<const float> flat);

 private:
  const ParameterInfo& checked(size_t index) const;

  ParameterRegistry registry_;
  std::unique_ptr<Buffer> values_, grads_;
};

}  // namespace vkg::nn
