#include "nn/ops/velocity.h"

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "shaders/common/velocity_push.h"

namespace vkg::nn {
namespace {

using VelocityPushBlock = shader::VelocityPush;

VelocityPushBlock geometry(const char* op, const Tensor& in, const Tensor& out) {
  if (in.rank() == 0 || in.numel() == 0)
    throw std::invalid_argument(std::string(op) + ": input of shape " + in.shape_string() +
                                " has no time axis");
  expect_shape(op, "output", out, in.shape);
  uint32_t time = in.dim(-1);
  return {in.numel() / time, time, 0, 0};
}

}  // namespace

void record_velocity(Recording& rec, const Tensor& x, const Tensor& v) {
  VelocityPushBlock push = geometry("velocity", x, v);
  launch(rec, "velocity.comp",
         {{x, Binding::TexelFloat, &push.offset_src}, {v, Binding::Write, &push.offset_dst}}, {},
         push, grid_stride_groups(rec.device(), x.numel()), "velocity");
}

void record_velocity_backward(Recording& rec, const Tensor& dv, const Tensor& dx, bool accumulate) {
  VelocityPushBlock push = geometry("velocity_backward", dv, dx);
  launch(rec, "velocity_backward.comp",
         {{dv, Binding::TexelFloat, &push.offset_src}, {dx, Binding::ReadWrite, &push.offset_dst}},
         {accumulate}, push, grid_stride_groups(rec.device(), dv.numel()), "velocity_backward");
}

}  // namespace vkg::nn
