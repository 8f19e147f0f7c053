#include "nn/ops/velocity.h"

#include "nn/ops/launch.h"
#include "runtime/device.h"

namespace vkg::nn {
namespace {

struct Push {
  uint32_t rows, time;
  uint32_t offset_in, offset_out;
};

Push geometry(const char* op, const Tensor& in, const Tensor& out) {
  if (in.rank() == 0 || in.numel() == 0)
    throw std::invalid_argument(std::string(op) + ": input of shape " + in.shape_string() +
                                " has no time axis");
  expect_shape(op, "output", out, in.shape);
  uint32_t time = in.dim(-1);
  return {in.numel() / time, time, in.offset, out.offset};
}

}  // namespace

void record_velocity(Recording& rec, const Tensor& x, const Tensor& v) {
  Push push = geometry("velocity", x, v);
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"velocity.comp", {Binding::Read, Binding::Write}, {}, sizeof(push)});
  rec.dispatch(pipeline, {x.range(), v.range()}, grid_stride_groups(x.numel()), push, "velocity");
}

void record_velocity_backward(Recording& rec, const Tensor& dv, const Tensor& dx, bool accumulate) {
  Push push = geometry("velocity_backward", dv, dx);
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"velocity_backward.comp", {Binding::Read, Binding::ReadWrite}, {accumulate}, sizeof(push)});
  rec.dispatch(pipeline, {dv.range(), dx.range()}, grid_stride_groups(dv.numel()), push,
               "velocity_backward");
}

}  // namespace vkg::nn
