#include "nn/parameter_store.h"

#include <algorithm>
#include <stdexcept>

namespace vkg::nn {

void ParameterStore::allocate(Device& device, uint64_t seed) {
  if (allocated()) throw std::logic_error("parameter store allocated twice");
  registry_.seal();
  std::vector<float> initial = registry_.initial_values(seed);
  values_ = std::make_unique<Buffer>(device, std::max<uint64_t>(initial.size(), 4) * 4);
  values_->upload(std::span<const float>(initial));
  std::vector<float> zeros(std::max<uint64_t>(registry_.trainable_floats(), 4), 0.0f);
  grads_ = std::make_unique<Buffer>(device, zeros.size() * 4);
  grads_->upload(std::span<const float>(zeros));
}

const ParameterInfo& ParameterStore::checked(size_t index) const {
  if (!allocated()) throw std::logic_error("parameter store used before allocate()");
  return registry_.at(index);
}

Tensor ParameterStore::value(size_t index) const {
  const ParameterInfo& p = checked(index);
  return Tensor(*values_, p.shape, static_cast<uint32_t>(p.offset));
}

Tensor ParameterStore::grad(size_t index) const {
  const ParameterInfo& p = checked(index);
  if (p.role != Role::Trainable)
    throw std::logic_error("parameter '" + p.name + "' is not trainable: it has no gradient");
  return Tensor(*grads_, p.shape, static_cast<uint32_t>(p.offset));
}

Tensor ParameterStore::trainable_values() const {
  if (!allocated()) throw std::logic_error("parameter store used before allocate()");
  return Tensor(*values_, {static_cast<uint32_t>(registry_.trainable_floats())});
}

Tensor ParameterStore::grads() const {
  if (!allocated()) throw std::logic_error("parameter store used before allocate()");
  return Tensor(*grads_, {static_cast<uint32_t>(registry_.trainable_floats())});
}

std::vector<float> ParameterStore::download() const {
  if (!allocated()) throw std::logic_error("parameter store used before allocate()");
  std::vector<float> flat(registry_.total_floats());
  values_->download(flat.data(), flat.size() * 4);
  return flat;
}

std::vector<float> ParameterStore::download_grads() const {
  if (!allocated()) throw std::logic_error("parameter store used before allocate()");
  std::vector<float> flat(registry_.trainable_floats());
  grads_->download(flat.data(), flat.size() * 4);
  return flat;
}

void ParameterStore::upload(std::span<const float> flat) {
  if (!allocated()) throw std::logic_error("parameter store used before allocate()");
  if (flat.size() != registry_.total_floats())
    throw std::invalid_argument("parameter upload of " + std::to_string(flat.size()) +
                                " floats, the store holds " +
                                std::to_string(registry_.total_floats()));
  values_->upload(flat);
}

}  // namespace vkg::nn
