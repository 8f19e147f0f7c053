#include "nn/ops/eltwise.h"

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "shaders/common/eltwise_backward_push.h"
#include "shaders/common/eltwise_push.h"

namespace vkg::nn {
namespace {

void same_size(const char* op, const Tensor& a, const Tensor& b, const char* name) {
  if (a.numel() != b.numel())
    throw std::invalid_argument(std::string(op) + ": " + name + " has " +
                                std::to_string(b.numel()) + " elements, x has " +
                                std::to_string(a.numel()));
}

}  // namespace

void record_leaky_relu(Recording& rec, const Tensor& x, const Tensor& y, float slope) {
  same_size("leaky_relu", x, y, "y");
  shader::EltwisePush push{x.numel(), slope, 0, 0};
  launch(rec, "eltwise.comp",
         {{x, Binding::TexelFloat4, &push.offset_x}, {y, Binding::Write, &push.offset_y}}, {}, push,
         grid_stride_groups(rec.device(), x.numel()), "leaky_relu");
}

void record_leaky_relu_backward(Recording& rec, const Tensor& x, const Tensor& dy, const Tensor& dx,
                                float slope, bool accumulate) {
  same_size("leaky_relu_backward", x, dy, "dy");
  same_size("leaky_relu_backward", x, dx, "dx");
  shader::EltwiseBackwardPush push{x.numel(), slope, 0, 0, 0};
  launch(rec, "eltwise_backward.comp",
         {{x, Binding::TexelFloat4, &push.offset_x},
          {dy, Binding::TexelFloat4, &push.offset_dy},
          {dx, Binding::ReadWrite, &push.offset_dx}},
         {accumulate}, push, grid_stride_groups(rec.device(), x.numel()), "leaky_relu_backward");
}

}  // namespace vkg::nn
