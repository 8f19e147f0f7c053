#include "nn/layers.h"

#include <cmath>
#include <stdexcept>

#include "nn/ops/concat.h"
#include "nn/ops/eltwise.h"
#include "nn/ops/interp.h"
#include "nn/ops/linear.h"
#include "nn/ops/velocity.h"

namespace vkg::nn {
namespace {

struct WeightAndBias {
  size_t weight, bias;
};

// PyTorch's conv/linear parameters: both uniform in ±1/sqrt(fan_in).
WeightAndBias register_weight_and_bias(ParameterStore& store, const std::string& name,
                                       std::vector<uint32_t> weight_shape, uint32_t out,
                                       uint32_t fan_in) {
  ParameterRegistry& r = store.registry();
  size_t w =
      r.add(name + ".weight", std::move(weight_shape), Role::Trainable, Init::FanInUniform, fan_in);
  size_t b = r.add(name + ".bias", {out}, Role::Trainable, Init::FanInUniform, fan_in);
  return {w, b};
}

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

// The backward of y = op(x; weight, bias): the data gradient into x when x takes one, and the
// weight and bias gradients unless the store was frozen when the forward ran. `data(dy, dx,
// accumulate)` and `weights(x, dy, dw, db)` record the op's two backward passes.
template <typename Data, typename Weights>
void push_weighted_backward(Graph& g, const ParameterStore& store, const Value& x, const Value& y,
                            size_t weight, size_t bias, Data data, Weights weights) {
  g.on_backward([&g, &store, x, y, weight, bias, frozen = g.frozen(store), data, weights] {
    if (!g.has_grad(y)) return;
    Tensor dy = g.grad(y);
    if (x.requires_grad()) {
      GradTarget dx = grad_target(g, x);
      data(dy, dx.tensor, dx.accumulate);
    }
    if (!frozen) weights(x.tensor, dy, store.grad(weight), store.grad(bias));
  });
}

// The ops a Then stands for, recorded one by one (a graph whose BatchNorms take batch
// statistics).
Value separately(Graph& g, const Value& y, const Then& then) {
  Value a = leaky_relu(g, y, then.slope);
  return then.bn ? (*then.bn)(g, a) : a;
}

// A layer's forward followed by what `then` stands for: the separate ops in training and
// batch-statistics graphs, the convolution's epilogue in an eval one (running statistics
// are constants it can fold in). forward(nullptr) records the plain op with its backward,
// forward(&epilogue) the fused one.
template <typename Forward>
Value followed_by(Graph& g, const Then& then, const Forward& forward) {
  if (g.pass() != Pass::Eval) return separately(g, forward(nullptr), then);
  ConvEpilogue e;
  e.slope = then.slope;
  BatchNormTensors bn;
  if (then.bn) {
    bn = then.bn->tensors();
    e.bn = &bn;
  }
  return forward(&e);
}

}  // namespace

Conv2d::Conv2d(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out,
               uint32_t kh, uint32_t kw, const Conv2dParams& params)
    : store_(store), out_(out), kh_(kh), kw_(kw), params_(params) {
  auto [w, b] = register_weight_and_bias(store, name, {out, in, kh, kw}, out, in * kh * kw);
  weight_ = w;
  bias_ = b;
}

Value Conv2d::operator()(Graph& g, const Value& x) const {
  return forward(g, x, nullptr);
}

Value Conv2d::operator()(Graph& g, const Value& x, const Then& then) const {
  return followed_by(g, then, [&](const ConvEpilogue* e) { return forward(g, x, e); });
}

Value Conv2d::forward(Graph& g, const Value& x, const ConvEpilogue* then) const {
  uint32_t oh =
      conv_output_size(x.dim(2), kh_, params_.stride_h, params_.pad_top, params_.pad_bottom);
  uint32_t ow =
      conv_output_size(x.dim(3), kw_, params_.stride_w, params_.pad_left, params_.pad_right);
  Value y = g.make({x.dim(0), out_, oh, ow}, then == nullptr);
  Tensor w = store_.value(weight_);
  if (then) {
    record_conv2d(g.rec(), x.tensor, w, store_.value(bias_), y.tensor, params_, *then);
    return y;
  }
  record_conv2d(g.rec(), x.tensor, w, store_.value(bias_), y.tensor, params_);
  push_weighted_backward(
      g, store_, x, y, weight_, bias_,
      [&g, w, p = params_](const Tensor& dy, const Tensor& dx, bool add) {
        record_conv2d_backward_data(g.rec(), dy, w, dx, p, add);
      },
      [&g, p = params_](const Tensor& in, const Tensor& dy, const Tensor& dw, const Tensor& db) {
        record_conv2d_backward_weight(g.rec(), in, dy, dw, db, p);
      });
  return y;
}

Conv1d::Conv1d(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out,
               uint32_t k, const Conv1dParams& params)
    : store_(store), out_(out), k_(k), params_(params) {
  auto [w, b] = register_weight_and_bias(store, name, {out, in, k}, out, in * k);
  weight_ = w;
  bias_ = b;
}

Value Conv1d::operator()(Graph& g, const Value& x) const {
  return forward(g, x, nullptr);
}

Value Conv1d::operator()(Graph& g, const Value& x, const Then& then) const {
  return followed_by(g, then, [&](const ConvEpilogue* e) { return forward(g, x, e); });
}

Value Conv1d::forward(Graph& g, const Value& x, const ConvEpilogue* then) const {
  uint32_t t = conv_output_size(x.dim(2), k_, params_.stride, params_.pad_left, params_.pad_right);
  Value y = g.make({x.dim(0), out_, t}, then == nullptr);
  Tensor w = store_.value(weight_);
  if (then) {
    record_conv1d(g.rec(), x.tensor, w, store_.value(bias_), y.tensor, params_, *then);
    return y;
  }
  record_conv1d(g.rec(), x.tensor, w, store_.value(bias_), y.tensor, params_);
  push_weighted_backward(
      g, store_, x, y, weight_, bias_,
      [&g, w, p = params_](const Tensor& dy, const Tensor& dx, bool add) {
        record_conv1d_backward_data(g.rec(), dy, w, dx, p, add);
      },
      [&g, p = params_](const Tensor& in, const Tensor& dy, const Tensor& dw, const Tensor& db) {
        record_conv1d_backward_weight(g.rec(), in, dy, dw, db, p);
      });
  return y;
}

ConvTranspose1d::ConvTranspose1d(ParameterStore& store, const std::string& name, uint32_t in,
                                 uint32_t out, uint32_t k, const ConvTranspose1dParams& params)
    : store_(store), out_(out), k_(k), params_(params) {
  // torch takes fan_in from the weight's size(1): O * k for a transposed conv's I x O x k.
  auto [w, b] = register_weight_and_bias(store, name, {in, out, k}, out, out * k);
  weight_ = w;
  bias_ = b;
}

Value ConvTranspose1d::operator()(Graph& g, const Value& x) const {
  return forward(g, x, nullptr);
}

Value ConvTranspose1d::operator()(Graph& g, const Value& x, const Then& then) const {
  return followed_by(g, then, [&](const ConvEpilogue* e) { return forward(g, x, e); });
}

Value ConvTranspose1d::forward(Graph& g, const Value& x, const ConvEpilogue* then) const {
  uint32_t l = conv_transpose_output_size(x.dim(2), k_, params_.stride, params_.padding);
  Value y = g.make({x.dim(0), out_, l}, then == nullptr);
  Tensor w = store_.value(weight_);
  if (then) {
    record_conv_transpose1d(g.rec(), x.tensor, w, store_.value(bias_), y.tensor, params_, *then);
    return y;
  }
  record_conv_transpose1d(g.rec(), x.tensor, w, store_.value(bias_), y.tensor, params_);
  push_weighted_backward(
      g, store_, x, y, weight_, bias_,
      [&g, w, p = params_](const Tensor& dy, const Tensor& dx, bool add) {
        record_conv_transpose1d_backward_data(g.rec(), dy, w, dx, p, add);
      },
      [&g, p = params_](const Tensor& in, const Tensor& dy, const Tensor& dw, const Tensor& db) {
        record_conv_transpose1d_backward_weight(g.rec(), in, dy, dw, db, p);
      });
  return y;
}

Linear::Linear(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out)
    : store_(store), out_(out) {
  auto [w, b] = register_weight_and_bias(store, name, {out, in}, out, in);
  weight_ = w;
  bias_ = b;
}

Value Linear::operator()(Graph& g, const Value& x) const {
  return forward(g, x, nullptr);
}

Value Linear::operator()(Graph& g, const Value& x, const Then& then) const {
  return followed_by(g, then, [&](const ConvEpilogue* e) { return forward(g, x, e); });
}

Value Linear::forward(Graph& g, const Value& x, const ConvEpilogue* then) const {
  Value y = g.make({x.dim(0), out_}, then == nullptr);
  Tensor w = store_.value(weight_);
  if (then) {
    record_linear(g.rec(), x.tensor, w, store_.value(bias_), y.tensor, *then);
    return y;
  }
  record_linear(g.rec(), x.tensor, w, store_.value(bias_), y.tensor);
  push_weighted_backward(
      g, store_, x, y, weight_, bias_,
      [&g, w](const Tensor& dy, const Tensor& dx, bool add) {
        record_linear_backward_data(g.rec(), dy, w, dx, add);
      },
      [&g](const Tensor& in, const Tensor& dy, const Tensor& dw, const Tensor& db) {
        record_linear_backward_weight(g.rec(), in, dy, dw, db);
      });
  return y;
}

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
                           {.update_running = false});
    return y;
  }
  Tensor saved = g.scratch({2 * channels});
  // n updates with the same batch statistics s are one with momentum 1 - (1 - m)^n:
  // r <- (1 - m)^n r + (1 - (1 - m)^n) s.
  BatchNormOptions options;
  options.momentum = 1.0f - float(std::pow(1.0 - options.momentum, g.batchnorm_passes()));
  record_batchnorm_train(g.rec(), x.tensor, y.tensor, bn, saved, options);
  g.on_backward([&g, &store = store_, x, y, gamma = bn.gamma, saved, channels, weight = weight_,
                 bias = bias_, frozen = g.frozen(store_)] {
    if (!g.has_grad(y)) return;
    // The kernel always produces all three gradients; what nothing may receive goes to
    // scratch.
    GradTarget dx = x.requires_grad() ? grad_target(g, x) : GradTarget{g.scratch(x.shape()), false};
    Tensor dgamma = frozen ? g.scratch({channels}) : store.grad(weight);
    Tensor dbeta = frozen ? g.scratch({channels}) : store.grad(bias);
    record_batchnorm_backward(g.rec(), x.tensor, g.grad(y), gamma, saved, dx.tensor, dgamma, dbeta,
                              dx.accumulate);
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

Value repeat_time(Graph& g, const Value& x, uint32_t frames) {
  Value y = g.make({x.dim(0), x.dim(1), frames}, x.requires_grad());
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
