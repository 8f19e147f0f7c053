#include "nn/ops/linear.h"

#include <stdexcept>

#include "nn/ops/conv.h"

namespace vkg::nn {
namespace {

void expect_matrix(const char* op, const char* name, const Tensor& t) {
  if (t.rank() != 2)
    throw std::invalid_argument(std::string(op) + ": " + name + " has shape " + t.shape_string() +
                                ", expected rank 2");
}

// N x F as the N x F x 1 x 1 tensor of a 1 x 1 convolution.
Tensor linear_as_4d(const Tensor& t) {
  return t.view({t.dim(0), t.dim(1), 1, 1});
}

void check_linear(const char* op, const Tensor& x, const Tensor& w, const Tensor& y,
                  const char* x_name, const char* y_name) {
  expect_matrix(op, x_name, x);
  expect_matrix(op, "weight", w);
  expect_matrix(op, y_name, y);
  expect_shape(op, "weight", w, {w.dim(0), x.dim(1)});
  expect_shape(op, y_name, y, {x.dim(0), w.dim(0)});
}

// The 1 x 1 convolution's params: stride 1, no padding.
Conv2dParams as_conv(const LinearParams& params) {
  Conv2dParams q;
  q.kernels = params.kernels;
  return q;
}

}  // namespace

void record_linear(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const LinearParams& params, bool accumulate) {
  check_linear("linear", x, w, y, "x", "y");
  record_conv2d(rec, linear_as_4d(x), linear_as_4d(w), bias, linear_as_4d(y), as_conv(params),
                accumulate);
}

void record_linear(Recording& rec, const Tensor& x, const Tensor& w, const Tensor& bias,
                   const Tensor& y, const LinearParams& params,
                   const Epilogue<BatchNormTensors>& epilogue) {
  check_linear("linear", x, w, y, "x", "y");
  record_conv2d(rec, linear_as_4d(x), linear_as_4d(w), bias, linear_as_4d(y), as_conv(params),
                epilogue);
}

void record_linear_backward_data(Recording& rec, const Tensor& dy, const Tensor& w,
                                 const Tensor& dx, const LinearParams& params, bool accumulate) {
  check_linear("linear_backward_data", dx, w, dy, "dx", "dy");
  record_conv2d_backward_data(rec, linear_as_4d(dy), linear_as_4d(w), linear_as_4d(dx),
                              as_conv(params), accumulate);
}

void record_linear_backward_weight(Recording& rec, const Tensor& x, const Tensor& dy,
                                   const Tensor& dw, const Tensor& db, const LinearParams& params) {
  check_linear("linear_backward_weight", x, dw, dy, "x", "dy");
  record_conv2d_backward_weight(rec, linear_as_4d(x), linear_as_4d(dy), linear_as_4d(dw), db,
                                as_conv(params));
}

}  // namespace vkg::nn
