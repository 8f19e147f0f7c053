#include "nn/layers.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "nn/ops/concat.h"
#include "nn/ops/eltwise.h"
#include "nn/ops/interp.h"
#include "nn/ops/linear.h"
#include "nn/ops/velocity.h"

namespace vkg::nn {
namespace {

// The gradient tensor a backward op writes into x's gradient, and whether it adds.
struct GradTarget {
  Tensor tensor;
  bool accumulate;
};

GradTarget grad_target(Graph& g, const Value& x) {
  Tensor t = g.grad(x);
  bool add = g.accumulate(x);
  return {t, add};
}

// Each weighted op's weight shape and fan-in (PyTorch's: both parameters uniform in
// ±1/sqrt(fan_in)), its output's shape for an input x (throwing when the kernel does not
// fit), and its record calls: forward (plain or with an epilogue) and the two backward passes
// (generic lambdas, since each stands for an overload set or a signature with defaults).
template <class Op>
struct Traits;

template <>
struct Traits<Conv2dOp> {
  static std::vector<uint32_t> weight_shape(const Conv2dOp& op) {
    return {op.out, op.in, op.kh, op.kw};
  }
  static uint32_t fan_in(const Conv2dOp& op) { return op.in * op.kh * op.kw; }
  static std::vector<uint32_t> output_shape(const Conv2dOp& op, const Value& x) {
    const Conv2dParams& p = op.params;
    return {x.dim(0), op.out,
            conv_output_size(x.dim(2), op.kh, p.stride_h, p.pad_top, p.pad_bottom),
            conv_output_size(x.dim(3), op.kw, p.stride_w, p.pad_left, p.pad_right)};
  }
  static constexpr auto forward = [](auto&&... a) { record_conv2d(a...); };
  static constexpr auto backward_data = [](auto&&... a) { record_conv2d_backward_data(a...); };
  static constexpr auto backward_weight = [](auto&&... a) { record_conv2d_backward_weight(a...); };
};

template <>
struct Traits<Conv1dOp> {
  static std::vector<uint32_t> weight_shape(const Conv1dOp& op) { return {op.out, op.in, op.k}; }
  static uint32_t fan_in(const Conv1dOp& op) { return op.in * op.k; }
  static std::vector<uint32_t> output_shape(const Conv1dOp& op, const Value& x) {
    const Conv1dParams& p = op.params;
    return {x.dim(0), op.out, conv_output_size(x.dim(2), op.k, p.stride, p.pad_left, p.pad_right)};
  }
  static constexpr auto forward = [](auto&&... a) { record_conv1d(a...); };
  static constexpr auto backward_data = [](auto&&... a) { record_conv1d_backward_data(a...); };
  static constexpr auto backward_weight = [](auto&&... a) { record_conv1d_backward_weight(a...); };
};

template <>
struct Traits<ConvTranspose1dOp> {
  static std::vector<uint32_t> weight_shape(const ConvTranspose1dOp& op) {
    return {op.in, op.out, op.k};
  }
  // torch takes fan_in from the weight's size(1): O * k for a transposed conv's I x O x k.
  static uint32_t fan_in(const ConvTranspose1dOp& op) { return op.out * op.k; }
  static std::vector<uint32_t> output_shape(const ConvTranspose1dOp& op, const Value& x) {
    const ConvTranspose1dParams& p = op.params;
    return {x.dim(0), op.out, conv_transpose_output_size(x.dim(2), op.k, p.stride, p.padding)};
  }
  static constexpr auto forward = [](auto&&... a) { record_conv_transpose1d(a...); };
  static constexpr auto backward_data = [](auto&&... a) {
    record_conv_transpose1d_backward_data(a...);
  };
  static constexpr auto backward_weight = [](auto&&... a) {
    record_conv_transpose1d_backward_weight(a...);
  };
};

template <>
struct Traits<LinearOp> {
  static std::vector<uint32_t> weight_shape(const LinearOp& op) { return {op.out, op.in}; }
  static uint32_t fan_in(const LinearOp& op) { return op.in; }
  static std::vector<uint32_t> output_shape(const LinearOp& op, const Value& x) {
    return {x.dim(0), op.out};
  }
  static constexpr auto forward = [](auto&&... a) { record_linear(a...); };
  static constexpr auto backward_data = [](auto&&... a) { record_linear_backward_data(a...); };
  static constexpr auto backward_weight = [](auto&&... a) { record_linear_backward_weight(a...); };
};

// An op's output: a new activation, or `into`, a destination laid out beforehand
// (ChannelJoin::part). A destination carries no gradient, so only an eval graph takes one.
Value output(Graph& g, const char* op, std::vector<uint32_t> shape, bool requires_grad,
             const Value* into) {
  if (!into) return g.make(std::move(shape), requires_grad);
  if (g.pass() != Pass::Eval)
    throw std::logic_error(std::string(op) + ": an output destination outside an eval graph");
  expect_shape(op, "destination", into->tensor, shape);
  return *into;
}

// What an epilogue stands for, recorded one op at a time (a graph whose BatchNorms take batch
// statistics, or one that trains and needs each intermediate value for the backward).
Value separately(Graph& g, const Value& y, const Epilogue<BatchNorm>& epilogue) {
  Value a = leaky_relu(g, y, epilogue.slope);
  return epilogue.bn ? (*epilogue.bn)(g, a) : a;
}

}  // namespace

template <class Op>
Weighted<Op>::Weighted(ParameterStore& store, const std::string& name, const Op& op)
    : store_(store), op_(op) {
  ParameterRegistry& r = store.registry();
  uint32_t fan_in = Traits<Op>::fan_in(op);
  parameters_.weight = r.add(name + ".weight", Traits<Op>::weight_shape(op), Role::Trainable,
                             Init::FanInUniform, fan_in);
  parameters_.bias = r.add(name + ".bias", {op.out}, Role::Trainable, Init::FanInUniform, fan_in);
}

template <class Op>
Value Weighted<Op>::operator()(Graph& g, const Value& x, const Value* into) const {
  return forward(g, x, nullptr, into);
}

template <class Op>
Value Weighted<Op>::operator()(Graph& g, const Value& x, const Epilogue<BatchNorm>& epilogue,
                               const Value* into) const {
  if (g.pass() != Pass::Eval) {
    if (into) throw std::logic_error("weighted layer: an output destination outside an eval graph");
    return separately(g, forward(g, x, nullptr, nullptr), epilogue);
  }
  Epilogue<BatchNormTensors> fused{epilogue.slope};
  BatchNormTensors bn;
  if (epilogue.bn) {
    bn = epilogue.bn->tensors();
    fused.bn = &bn;
  }
  return forward(g, x, &fused, into);
}

template <class Op>
std::vector<uint32_t> Weighted<Op>::output_shape(const Value& x) const {
  return Traits<Op>::output_shape(op_, x);
}

template <class Op>
Value Weighted<Op>::forward(Graph& g, const Value& x, const Epilogue<BatchNormTensors>* epilogue,
                            const Value* into) const {
  using T = Traits<Op>;
  auto params = op_.params;
  params.kernels = g.kernels();
  Value y = output(g, "weighted layer", T::output_shape(op_, x), epilogue == nullptr, into);
  Tensor w = store_.value(parameters_.weight), bias = store_.value(parameters_.bias);
  if (epilogue) {
    T::forward(g.rec(), x.tensor, w, bias, y.tensor, params, *epilogue);
    return y;
  }
  T::forward(g.rec(), x.tensor, w, bias, y.tensor, params, false);
  g.on_backward(
      [&g, &store = store_, x, y, w, params, ids = parameters_, frozen = g.frozen(store_)] {
        if (!g.has_grad(y)) return;
        Tensor dy = g.grad(y);
        if (x.requires_grad()) {
          GradTarget dx = grad_target(g, x);
          T::backward_data(g.rec(), dy, w, dx.tensor, params, dx.accumulate);
        }
        // The weight and bias gradients, unless the store was frozen when the forward ran.
        if (!frozen)
          T::backward_weight(g.rec(), x.tensor, dy, store.grad(ids.weight), store.grad(ids.bias),
                             params);
      });
  return y;
}

template class Weighted<Conv2dOp>;
template class Weighted<Conv1dOp>;
template class Weighted<ConvTranspose1dOp>;
template class Weighted<LinearOp>;

BatchNorm::BatchNorm(ParameterStore& store, const std::string& name, uint32_t channels)
    : store_(store) {
  ParameterRegistry& r = store.registry();
  weight_ = r.add(name + ".weight", {channels}, Role::Trainable, Init::Ones);
  bias_ = r.add(name + ".bias", {channels}, Role::Trainable, Init::Zeros);
  running_mean_ = r.add(name + ".running_mean", {channels}, Role::RunningStat, Init::Zeros);
  running_var_ = r.add(name + ".running_var", {channels}, Role::RunningStat, Init::Ones);
  r.add_batch_counter(name + ".num_batches_tracked");
}

BatchNormTensors BatchNorm::tensors() const {
  return {store_.value(weight_), store_.value(bias_), store_.value(running_mean_),
          store_.value(running_var_)};
}

Value BatchNorm::operator()(Graph& g, const Value& x) const {
  Value y = g.make(x.shape(), true);  // gamma and beta take gradients
  BatchNormTensors bn = tensors();
  if (g.pass() == Pass::Eval) {
    record_batchnorm_eval(g.rec(), x.tensor, y.tensor, bn);
    return y;
  }
  uint32_t channels = x.dim(1);
  if (g.pass() == Pass::BatchStatistics) {
    record_batchnorm_train(g.rec(), x.tensor, y.tensor, bn, g.scratch({2 * channels}),
                           {.update_running = false, .kernels = g.kernels()});
    return y;
  }
  Tensor saved = g.scratch({2 * channels});
  // n updates with the same batch statistics s are one with momentum 1 - (1 - m)^n:
  // r <- (1 - m)^n r + (1 - (1 - m)^n) s.
  BatchNormOptions options;
  options.momentum = 1.0f - float(std::pow(1.0 - options.momentum, g.batchnorm_passes()));
  options.kernels = g.kernels();
  options.ranks = g.ranks();
  record_batchnorm_train(g.rec(), x.tensor, y.tensor, bn, saved, options);
  g.on_backward([&g, &store = store_, x, y, gamma = bn.gamma, saved, channels, weight = weight_,
                 bias = bias_, frozen = g.frozen(store_), ranks = g.ranks()] {
    if (!g.has_grad(y)) return;
    // The kernel always produces all three gradients; what nothing may receive goes to
    // scratch.
    GradTarget dx = x.requires_grad() ? grad_target(g, x) : GradTarget{g.scratch(x.shape()), false};
    Tensor dgamma = frozen ? g.scratch({channels}) : store.grad(weight);
    Tensor dbeta = frozen ? g.scratch({channels}) : store.grad(bias);
    record_batchnorm_backward(g.rec(), x.tensor, g.grad(y), gamma, saved, dx.tensor, dgamma, dbeta,
                              dx.accumulate, g.kernels(), ranks);
  });
  return y;
}

Value leaky_relu(Graph& g, const Value& x, float slope) {
  Value y = g.make(x.shape(), x.requires_grad());
  record_leaky_relu(g.rec(), x.tensor, y.tensor, slope);
  g.on_backward([&g, x, y, slope] {
    if (!g.has_grad(y) || !x.requires_grad()) return;
    GradTarget dx = grad_target(g, x);
    record_leaky_relu_backward(g.rec(), x.tensor, g.grad(y), dx.tensor, slope, dx.accumulate);
  });
  return y;
}

Value concat(Graph& g, const std::vector<Value>& parts) {
  if (parts.empty()) throw std::invalid_argument("concat of no values");
  std::vector<uint32_t> shape = parts[0].shape();
  shape.at(1) = 0;
  bool requires_grad = false;
  std::vector<Tensor> tensors;
  for (const Value& p : parts) {
    shape[1] += p.dim(1);
    requires_grad = requires_grad || p.requires_grad();
    tensors.push_back(p.tensor);
  }
  Value y = g.make(shape, requires_grad);
  record_concat(g.rec(), tensors, y.tensor);
  g.on_backward([&g, parts, y] {
    if (!g.has_grad(y)) return;
    // One split writes every part's gradient under one accumulate flag. When some parts'
    // gradients were started by other ops and some not (a value shared with another branch,
    // such as an audio encoding both DR² branches decode), the new ones are zeroed first and
    // every part adds. Parts that take no gradient get a scratch destination.
    bool started = false;
    for (const Value& p : parts) started = started || g.has_grad(p);
    std::vector<Tensor> grads;
    for (const Value& p : parts) {
      if (!p.requires_grad())
        grads.push_back(g.scratch(p.shape()));
      else
        grads.push_back(started ? g.grad_for_adding(p) : grad_target(g, p).tensor);
    }
    record_split(g.rec(), g.grad(y), grads, started);
  });
  return y;
}

ChannelJoin::ChannelJoin(Graph& g, std::vector<std::vector<uint32_t>> part_shapes)
    : shapes_(std::move(part_shapes)) {
  if (shapes_.empty()) throw std::invalid_argument("a channel join of no parts");
  std::vector<uint32_t> shape = shapes_[0];
  if (shape.size() < 2) throw std::invalid_argument("a channel join of parts without channels");
  shape[1] = 0;
  for (const auto& s : shapes_) {
    bool fits = s.size() == shape.size();
    for (size_t d = 0; fits && d < s.size(); ++d) fits = d == 1 || s[d] == shape[d];
    if (!fits) throw std::invalid_argument("a channel join's parts differ beyond their channels");
    shape[1] += s[1];
  }
  if (g.pass() != Pass::Eval || shape[0] != 1) return;
  whole_ = g.make(shape, false);
  uint32_t offset = whole_->tensor.offset;
  for (const auto& s : shapes_) {
    parts_.push_back({Tensor(*whole_->tensor.buffer, s, offset)});
    offset += parts_.back().tensor.numel();
  }
}

Value ChannelJoin::join(Graph& g, const std::vector<Value>& parts) const {
  if (parts.size() != shapes_.size())
    throw std::invalid_argument("a channel join of " + std::to_string(shapes_.size()) +
                                " parts given " + std::to_string(parts.size()));
  for (size_t i = 0; i < parts.size(); ++i)
    if (parts[i].shape() != shapes_[i])
      throw std::invalid_argument("a channel join's part " + std::to_string(i) + " has shape " +
                                  parts[i].tensor.shape_string() + ", not the one laid out");
  if (!whole_) return concat(g, parts);
  for (size_t i = 0; i < parts.size(); ++i) {
    const Tensor &made = parts[i].tensor, &slot = parts_[i].tensor;
    if (made.buffer != slot.buffer || made.offset != slot.offset)
      record_concat(g.rec(), {made}, slot);
  }
  return *whole_;
}

Value repeat_time(Graph& g, const Value& x, uint32_t frames, const Value* into) {
  Value y = output(g, "repeat_time", {x.dim(0), x.dim(1), frames}, x.requires_grad(), into);
  record_repeat_time(g.rec(), x.tensor, y.tensor);
  g.on_backward([&g, x, y] {
    if (!g.has_grad(y) || !x.requires_grad()) return;
    GradTarget dx = grad_target(g, x);
    record_repeat_time_backward(g.rec(), g.grad(y), dx.tensor, dx.accumulate);
  });
  return y;
}

Value interpolate_linear(Graph& g, const Value& x, uint32_t frames) {
  Value y = g.make({x.dim(0), x.dim(1), frames}, x.requires_grad());
  record_interpolate_linear(g.rec(), x.tensor, y.tensor);
  g.on_backward([&g, x, y] {
    if (!g.has_grad(y) || !x.requires_grad()) return;
    GradTarget dx = grad_target(g, x);
    record_interpolate_linear_backward(g.rec(), g.grad(y), dx.tensor, dx.accumulate);
  });
  return y;
}

Value velocity(Graph& g, const Value& x) {
  Value v = g.make(x.shape(), x.requires_grad());
  record_velocity(g.rec(), x.tensor, v.tensor);
  g.on_backward([&g, x, v] {
    if (!g.has_grad(v) || !x.requires_grad()) return;
    GradTarget dx = grad_target(g, x);
    record_velocity_backward(g.rec(), g.grad(v), dx.tensor, dx.accumulate);
  });
  return v;
}

}  // namespace vkg::nn
