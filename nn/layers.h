#pragma once
// The layers networks are built from, with PyTorch's names, layouts and default
// initialisation. A layer registers its parameters in a ParameterStore when it is built;
// calling it records its forward op into the Graph and pushes its backward next to it, so
// each layer's two halves read side by side. Ops without parameters are plain functions.
#include <string>
#include <vector>

#include "nn/graph.h"
#include "nn/ops/batchnorm.h"
#include "nn/ops/conv.h"

namespace vkg::nn {

class BatchNorm;

// What follows a convolution in the network table: LeakyReLU with `slope` (0: ReLU), then
// `bn` when given. An inference graph runs all three as one kernel (the convolution's
// epilogue); a training graph records them as separate ops, whose backward passes need each
// intermediate value.
struct Then {
  float slope;
  const BatchNorm* bn = nullptr;
};

class Conv2d {
 public:
  // x N x in x H x W -> N x out x OH x OW; weight out x in x kh x kw, bias out.
  Conv2d(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out, uint32_t kh,
         uint32_t kw, const Conv2dParams& params);
  Value operator()(Graph& g, const Value& x) const;
  Value operator()(Graph& g, const Value& x, const Then& then) const;

 private:
  // The op with its backward, or (inference) fused with `then`'s epilogue.
  Value forward(Graph& g, const Value& x, const ConvEpilogue* then) const;
  ParameterStore& store_;
  size_t weight_, bias_;
  uint32_t out_, kh_, kw_;
  Conv2dParams params_;
};

class Conv1d {
 public:
  // x N x in x T -> N x out x T_out; weight out x in x k, bias out.
  Conv1d(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out, uint32_t k,
         const Conv1dParams& params);
  Value operator()(Graph& g, const Value& x) const;
  Value operator()(Graph& g, const Value& x, const Then& then) const;

 private:
  // The op with its backward, or (inference) fused with `then`'s epilogue.
  Value forward(Graph& g, const Value& x, const ConvEpilogue* then) const;
  ParameterStore& store_;
  size_t weight_, bias_;
  uint32_t out_, k_;
  Conv1dParams params_;
};

class ConvTranspose1d {
 public:
  // x N x in x L -> N x out x L_out; weight in x out x k (PyTorch's layout), bias out.
  ConvTranspose1d(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out,
                  uint32_t k, const ConvTranspose1dParams& params);
  Value operator()(Graph& g, const Value& x) const;
  Value operator()(Graph& g, const Value& x, const Then& then) const;

 private:
  // The op with its backward, or (inference) fused with `then`'s epilogue.
  Value forward(Graph& g, const Value& x, const ConvEpilogue* then) const;
  ParameterStore& store_;
  size_t weight_, bias_;
  uint32_t out_, k_;
  ConvTranspose1dParams params_;
};

class Linear {
 public:
  // x N x in -> N x out; weight out x in, bias out.
  Linear(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out);
  Value operator()(Graph& g, const Value& x) const;
  Value operator()(Graph& g, const Value& x, const Then& then) const;

 private:
  // The op with its backward, or (inference) fused with `then`'s epilogue.
  Value forward(Graph& g, const Value& x, const ConvEpilogue* then) const;
  ParameterStore& store_;
  size_t weight_, bias_;
  uint32_t out_;
};

// BatchNorm1d / BatchNorm2d by the rank of its input (N x C x T or N x C x H x W): batch
// statistics when the graph trains, running statistics when it evaluates.
class BatchNorm {
 public:
  BatchNorm(ParameterStore& store, const std::string& name, uint32_t channels);
  Value operator()(Graph& g, const Value& x) const;
  BatchNormTensors tensors() const;

 private:
  ParameterStore& store_;
  size_t weight_, bias_, running_mean_, running_var_;
};

Value leaky_relu(Graph& g, const Value& x, float slope = 0.2f);
inline Value relu(Graph& g, const Value& x) {
  return leaky_relu(g, x, 0.0f);
}
// cat(parts, dim=1) of N x C_i x ... values.
Value concat(Graph& g, const std::vector<Value>& parts);
// N x C -> N x C x T, each value repeated over time.
Value repeat_time(Graph& g, const Value& x, uint32_t frames);
// F.interpolate(x, size=frames, mode="linear", align_corners=False) of N x C x T.
Value interpolate_linear(Graph& g, const Value& x, uint32_t frames);
// Frame-to-frame differences along time (0 at the first frame), N x C x T.
Value velocity(Graph& g, const Value& x);

}  // namespace vkg::nn
