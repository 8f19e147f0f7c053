#include "nn/ops/batchnorm.h"

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "shaders/common/batchnorm_backward_push.h"
#include "shaders/common/batchnorm_push.h"

namespace vkg::nn {
namespace {

struct Layout {
  uint32_t batch, channels, spatial;
};

// N x C x (spatial axes): rank 3 for BatchNorm1d, 4 for BatchNorm2d.
Layout layout_of(const char* op, const Tensor& x) {
  if (x.rank() != 3 && x.rank() != 4)
    throw std::invalid_argument(std::string(op) + ": x has shape " + x.shape_string() +
                                ", expected N x C x T or N x C x H x W");
  Layout l{x.dim(0), x.dim(1), 1};
  for (uint32_t i = 2; i < x.rank(); ++i) l.spatial *= x.dim(i);
  if (l.batch * l.spatial == 0 || l.channels == 0)
    throw std::invalid_argument(std::string(op) + ": x has shape " + x.shape_string() +
                                ", which is empty");
  return l;
}

void expect_channels(const char* op, const BatchNormTensors& bn, uint32_t c) {
  expect_shape(op, "gamma", bn.gamma, {c});
  expect_shape(op, "beta", bn.beta, {c});
  expect_shape(op, "running_mean", bn.running_mean, {c});
  expect_shape(op, "running_var", bn.running_var, {c});
}

// batchnorm.comp in training mode (saves the batch statistics and updates the running
// ones) or, with no `saved`, in eval mode (reads the running statistics only).
void dispatch_forward(Recording& rec, const char* op, const Layout& l, const Tensor& x,
                      const Tensor& y, const BatchNormTensors& bn, const BatchNormOptions& options,
                      const Tensor* saved) {
  bool train = saved != nullptr;

  shader::BatchNormPush push{};
  push.batch = l.batch;
  push.channels = l.channels;
  push.spatial = l.spatial;
  push.eps = options.eps;
  push.momentum = options.momentum;
  using B = Binding;
  // The bindings are declared as the shader declares them, in both modes (eval only reads
  // the running statistics, and the disjoint ranges of layers need no extra barriers); the
  // saved-stats binding is unused in eval mode.
  launch(rec, "batchnorm.comp",
         {{x, B::Read, &push.offset_x},
          {y, B::Write, &push.offset_y},
          {bn.gamma, B::Read, &push.offset_gamma},
          {bn.beta, B::Read, &push.offset_beta},
          {bn.running_mean, B::ReadWrite, &push.offset_mean},
          {bn.running_var, B::ReadWrite, &push.offset_var},
          {train ? *saved : Tensor(), B::Write, &push.offset_saved}},
         {train}, push, {l.channels}, op);
}

}  // namespace

void record_batchnorm_train(Recording& rec, const Tensor& x, const Tensor& y,
                            const BatchNormTensors& bn, const Tensor& saved,
                            const BatchNormOptions& options) {
  const char* op = "batchnorm_train";
  Layout l = layout_of(op, x);
  expect_shape(op, "y", y, x.shape);
  expect_channels(op, bn, l.channels);
  expect_shape(op, "saved", saved, {2 * l.channels});
  if (l.batch * l.spatial < 2)
    throw std::invalid_argument(std::string(op) + ": x has shape " + x.shape_string() +
                                ": training needs more than one value per channel");
  dispatch_forward(rec, op, l, x, y, bn, options, &saved);
}

void record_batchnorm_eval(Recording& rec, const Tensor& x, const Tensor& y,
                           const BatchNormTensors& bn, const BatchNormOptions& options) {
  const char* op = "batchnorm_eval";
  Layout l = layout_of(op, x);
  expect_shape(op, "y", y, x.shape);
  expect_channels(op, bn, l.channels);
  dispatch_forward(rec, op, l, x, y, bn, options, nullptr);
}

void record_batchnorm_backward(Recording& rec, const Tensor& x, const Tensor& dy,
                               const Tensor& gamma, const Tensor& saved, const Tensor& dx,
                               const Tensor& dgamma, const Tensor& dbeta, bool accumulate) {
  const char* op = "batchnorm_backward";
  Layout l = layout_of(op, x);
  expect_shape(op, "dy", dy, x.shape);
  expect_shape(op, "dx", dx, x.shape);
  expect_shape(op, "gamma", gamma, {l.channels});
  expect_shape(op, "saved", saved, {2 * l.channels});
  expect_shape(op, "dgamma", dgamma, {l.channels});
  expect_shape(op, "dbeta", dbeta, {l.channels});
  shader::BatchNormBackwardPush push{l.batch, l.channels, l.spatial};
  using B = Binding;
  launch(rec, "batchnorm_backward.comp",
         {{x, B::Read, &push.offset_x},
          {dy, B::Read, &push.offset_dy},
          {gamma, B::Read, &push.offset_gamma},
          {saved, B::Read, &push.offset_saved},
          {dx, B::ReadWrite, &push.offset_dx},
          {dgamma, B::ReadWrite, &push.offset_dgamma},
          {dbeta, B::ReadWrite, &push.offset_dbeta}},
         {accumulate}, push, {l.channels}, "batchnorm_backward");
}

}  // namespace vkg::nn
