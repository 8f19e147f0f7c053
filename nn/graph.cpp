#include "nn/graph.h"

#include <stdexcept>

namespace vkg::nn {

Graph::Graph(Recording& rec, Pass pass, const KernelChoices& kernels)
    : rec_(rec),
      pass_(pass),
      kernels_(kernels),
      activations_(rec.device()),
      gradients_(rec.device()) {}

Value Graph::make(std::vector<uint32_t> shape, bool requires_grad) {
  Value v{activations_.allocate(shape)};
  if (training() && requires_grad) {
    v.grad_slot = static_cast<int>(slots_.size());
    slots_.push_back({std::move(shape)});
  }
  return v;
}

Value Graph::view(const Value& v, std::vector<uint32_t> shape) const {
  return {v.tensor.view(std::move(shape)), v.grad_slot};
}

Tensor Graph::grad(const Value& v) {
  if (!v.requires_grad()) throw std::logic_error("grad() of a value that takes no gradient");
  Slot& s = slots_.at(size_t(v.grad_slot));
  if (!s.allocated) {
    s.grad = gradients_.allocate(s.shape);
    s.allocated = true;
  }
  return s.grad.view(v.shape());
}

bool Graph::accumulate(const Value& v) {
  Slot& s = slots_.at(size_t(v.grad_slot));
  bool add = s.written;
  s.written = true;
  return add;
}

bool Graph::has_grad(const Value& v) const {
  return v.requires_grad() && slots_.at(size_t(v.grad_slot)).written;
}

Tensor Graph::grad_for_adding(const Value& v) {
  Tensor g = grad(v);
  if (!accumulate(v)) rec_.fill(*g.buffer, 0, uint64_t(g.offset) * 4, uint64_t(g.numel()) * 4);
  return g;
}

Tensor Graph::seed_grad(const Value& v) {
  Tensor g = grad(v);
  accumulate(v);
  return g;
}

void Graph::upload(const Tensor& t, std::span<const float> values) {
  for (Arena* a : {&activations_, &gradients_})
    if (a->owns(t)) return a->upload(t, values);
  throw std::invalid_argument("upload: tensor " + t.shape_string() + " is not one of the graph's");
}

std::vector<float> Graph::download(const Tensor& t) const {
  for (const Arena* a : {&activations_, &gradients_})
    if (a->owns(t)) return a->download(t);
  throw std::invalid_argument("download: tensor " + t.shape_string() +
                              " is not one of the graph's");
}

void Graph::on_backward(std::function<void()> step) {
  if (training()) tape_.push_back(std::move(step));
}

void Graph::backward() {
  if (!training()) throw std::logic_error("backward() on an evaluation graph");
  for (auto it = tape_.rbegin(); it != tape_.rend(); ++it) (*it)();
  tape_.clear();
}

void Graph::zero_grads(const ParameterStore& store) {
  rec_.fill(store.grad_buffer(), 0);
}

}  // namespace vkg::nn
