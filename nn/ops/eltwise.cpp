#include "nn/ops/eltwise.h"

#include "nn/ops/launch.h"
#include "runtime/device.h"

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
  struct {
    uint32_t count;
    float slope;
    uint32_t offset_x, offset_y;
  } push{x.numel(), slope, x.offset, y.offset};
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"eltwise.comp", {Binding::Read, Binding::Write}, {}, sizeof(push)});
  rec.dispatch(pipeline, {x.range(), y.range()}, grid_stride_groups(x.numel()), push, "leaky_relu");
}

void record_leaky_relu_backward(Recording& rec, const Tensor& x, const Tensor& dy, const Tensor& dx,
                                float slope, bool accumulate) {
  same_size("leaky_relu_backward", x, dy, "dy");
  same_size("leaky_relu_backward", x, dx, "dx");
  struct {
    uint32_t count;
    float slope;
    uint32_t offset_x, offset_dy, offset_dx;
  } push{x.numel(), slope, x.offset, dy.offset, dx.offset};
  const Pipeline& pipeline =
      rec.device().pipelines().get({"eltwise_backward.comp",
                                    {Binding::Read, Binding::Read, Binding::ReadWrite},
                                    {accumulate},
                                    sizeof(push)});
  rec.dispatch(pipeline, {x.range(), dy.range(), dx.range()}, grid_stride_groups(x.numel()), push,
               "leaky_relu_backward");
}

}  // namespace vkg::nn
