#include "nn/ops/interp.h"

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "shaders/common/interp_push.h"

namespace vkg::nn {
namespace {

using InterpPushBlock = shader::InterpPush;

// `in` is the tensor read (x, or dy for the backward pass), `out` the one written.
InterpPushBlock check_interp(const char* op, const char* in_name, const Tensor& in,
                             const char* out_name, const Tensor& out, bool backward) {
  if (in.rank() != 3)
    throw std::invalid_argument(std::string(op) + ": " + in_name + " has shape " +
                                in.shape_string() + ", expected N x C x T");
  if (out.rank() != 3 || out.dim(0) != in.dim(0) || out.dim(1) != in.dim(1))
    throw std::invalid_argument(std::string(op) + ": " + out_name + " has shape " +
                                out.shape_string() + ", expected [" + std::to_string(in.dim(0)) +
                                ", " + std::to_string(in.dim(1)) + ", T]");
  uint32_t n_in = backward ? out.dim(2) : in.dim(2);
  uint32_t n_out = backward ? in.dim(2) : out.dim(2);
  if (n_in == 0 || n_out == 0) throw std::invalid_argument(std::string(op) + ": empty time axis");
  // The shaders evaluate source positions like (2t + 1) * n_in in 32-bit signed integers.
  uint64_t longest = std::max(n_in, n_out);
  if ((2 * longest + 3) * longest >= (1ull << 31))
    throw std::invalid_argument(std::string(op) + ": time lengths " + std::to_string(n_in) +
                                " -> " + std::to_string(n_out) + " are too long");
  return {in.dim(0) * in.dim(1), n_in, n_out, 0, 0};
}

}  // namespace

void record_interpolate_linear(Recording& rec, const Tensor& x, const Tensor& y) {
  InterpPushBlock push = check_interp("interpolate_linear", "x", x, "y", y, false);
  launch(rec, "interp.comp",
         {{x, Binding::TexelFloat, &push.offset_src}, {y, Binding::Write, &push.offset_dst}}, {},
         push, grid_stride_groups(rec.device(), uint64_t(y.numel())), "interpolate_linear");
}

void record_interpolate_linear_backward(Recording& rec, const Tensor& dy, const Tensor& dx,
                                        bool accumulate) {
  InterpPushBlock push = check_interp("interpolate_linear_backward", "dy", dy, "dx", dx, true);
  launch(rec, "interp_backward.comp",
         {{dy, Binding::TexelFloat, &push.offset_src}, {dx, Binding::ReadWrite, &push.offset_dst}},
         {accumulate}, push, grid_stride_groups(rec.device(), uint64_t(dx.numel())),
         "interpolate_linear_backward");
}

}  // namespace vkg::nn
