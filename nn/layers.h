#pragma once
// The layers networks are built from, with PyTorch's names, layouts and default
// initialisation. A layer registers its parameters in a ParameterStore when it is built;
// calling it records its forward op into the Graph and pushes its backward next to it, so
// each layer's two halves read side by side. Ops without parameters are plain functions.
#include <concepts>
#include <optional>
#include <string>
#include <vector>

#include "nn/graph.h"
#include "nn/ops/batchnorm.h"
#include "nn/ops/conv.h"
#include "nn/ops/linear.h"

namespace vkg::nn {

class BatchNorm;

// The weighted ops a layer can be, in PyTorch's terms; layers.cpp gives each its weight's
// shape, its output's shape and its record calls.
struct Conv2dOp {  // x N x in x H x W -> N x out x OH x OW; weight out x in x kh x kw
  uint32_t in, out, kh, kw;
  Conv2dParams params;
};
struct Conv1dOp {  // x N x in x T -> N x out x T_out; weight out x in x k
  uint32_t in, out, k;
  Conv1dParams params;
};
struct ConvTranspose1dOp {  // x N x in x L -> N x out x L_out; weight in x out x k (PyTorch's)
  uint32_t in, out, k;
  ConvTranspose1dParams params;
};
struct LinearOp {  // x N x in -> N x out; weight out x in
  uint32_t in, out;
  LinearParams params;
};

// A layer of one weighted op: registers `name`.weight and `name`.bias (bias: out) with
// PyTorch's initialisation, and records the op with the kernel choices of the graph it is
// called in (those of its params are replaced). Each op's constructor takes its fields after
// the store and the name, as PyTorch's modules do.
template <class Op>
class Weighted {
 public:
  Weighted(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out, uint32_t kh,
           uint32_t kw, const Conv2dParams& params) requires std::same_as<Op, Conv2dOp>
      : Weighted(store, name, Op{in, out, kh, kw, params}) {}
  Weighted(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out, uint32_t k,
           const Conv1dParams& params) requires std::same_as<Op, Conv1dOp>
      : Weighted(store, name, Op{in, out, k, params}) {}
  Weighted(ParameterStore& store, const std::string& name, uint32_t in, uint32_t out, uint32_t k,
           const ConvTranspose1dParams& params) requires std::same_as<Op, ConvTranspose1dOp>
      : Weighted(store, name, Op{in, out, k, params}) {}
  Weighted(ParameterStore& store, const std::string& name, uint32_t in,
           uint32_t out) requires std::same_as<Op, LinearOp> : Weighted(store, name, Op{in, out}) {}
  Weighted(ParameterStore& store, const std::string& name, const Op& op);

  // `into`, when given, is where the output goes (a ChannelJoin's part, in an eval graph).
  Value operator()(Graph& g, const Value& x, const Value* into = nullptr) const;
  // The op followed by its epilogue: in an eval graph one fused kernel (running statistics
  // are constants it can fold in), otherwise the separate ops with their backward passes.
  Value operator()(Graph& g, const Value& x, const Epilogue<BatchNorm>& epilogue,
                   const Value* into = nullptr) const;
  // The shape the op makes of x (throwing when its kernel does not fit x).
  std::vector<uint32_t> output_shape(const Value& x) const;

 private:
  struct Parameters {
    size_t weight, bias;
  };
  // The op with its backward, or (inference) fused with `epilogue`.
  Value forward(Graph& g, const Value& x, const Epilogue<BatchNormTensors>* epilogue,
                const Value* into) const;

  ParameterStore& store_;
  Op op_;
  Parameters parameters_;
};

using Conv2d = Weighted<Conv2dOp>;
using Conv1d = Weighted<Conv1dOp>;
using ConvTranspose1d = Weighted<ConvTranspose1dOp>;
using Linear = Weighted<LinearOp>;
extern template class Weighted<Conv2dOp>;
extern template class Weighted<Conv1dOp>;
extern template class Weighted<ConvTranspose1dOp>;
extern template class Weighted<LinearOp>;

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

// A concatenation along the channels laid out before its parts are made, so that the ops
// making them can write straight into it. In an eval graph at batch 1 each part's channels are
// one contiguous run of the whole: part(i) is then a slice of it, the destination to give the
// op that makes part i, and join() copies only the parts that were not written there. In any
// other graph (one that trains, or takes batch statistics) or at a batch of several, part(i) is
// null and join() is concat().
class ChannelJoin {
 public:
  // The parts' shapes, N x C_i x ..., equal but for C_i.
  ChannelJoin(Graph& g, std::vector<std::vector<uint32_t>> part_shapes);
  const Value* part(size_t i) const { return whole_ ? &parts_.at(i) : nullptr; }
  // cat(parts, dim=1); parts[i] must have the i-th shape given to the constructor.
  Value join(Graph& g, const std::vector<Value>& parts) const;

 private:
  std::vector<std::vector<uint32_t>> shapes_;
  std::optional<Value> whole_;
  std::vector<Value> parts_;
};

// N x C -> N x C x T, each value repeated over time.
Value repeat_time(Graph& g, const Value& x, uint32_t frames, const Value* into = nullptr);
// F.interpolate(x, size=frames, mode="linear", align_corners=False) of N x C x T.
Value interpolate_linear(Graph& g, const Value& x, uint32_t frames);
// Frame-to-frame differences along time (0 at the first frame), N x C x T.
Value velocity(Graph& g, const Value& x);

}  // namespace vkg::nn
