#include "nn/ops/loss.h"

#include "nn/ops/launch.h"
#include "nn/ops/reduce.h"
#include "runtime/device.h"
#include "shaders/common/loss_push.h"

namespace vkg::nn {
namespace {

// The loss.comp modes (its MODE specialization constant).
enum class Mode : uint32_t { L1 = 0, Mse = 1, VelocityL1 = 2, FirstFrameL1 = 3, SquaredTo = 4 };

// Element offsets and chunk are set by dispatch().
using LossPushBlock = shader::LossPush;

void check_common(const char* op, const Tensor& pred, const Tensor& value, const Tensor& grad) {
  if (pred.numel() == 0) throw std::invalid_argument(std::string(op) + ": pred is empty");
  if (value.numel() != 1)
    throw std::invalid_argument(std::string(op) + ": value has shape " + value.shape_string() +
                                ", expected one element");
  expect_shape(op, "grad", grad, pred.shape);
}

void dispatch(Recording& rec, const char* op, Mode mode, bool add_value, const Tensor& pred,
              const Tensor& target, const Tensor& value, const Tensor& grad, LossPushBlock push) {
  // Large losses split into stretches of at least 4096 elements, one workgroup each, as the
  // device decides (the losses take no kernel choices: their split path runs on any device).
  uint32_t splits = reduction_splits(rec.device(), {}, 1, push.count, 4096);
  push.chunk = (push.count + splits - 1) / splits;
  const Buffer* shares = splits > 1 ? &rec.scratch(uint64_t(splits) * 4) : nullptr;
  launch(rec, "loss.comp",
         {{pred, Binding::TexelFloat, &push.offset_pred},
          {target, Binding::TexelFloat, &push.offset_target},
          shares ? Arg(*shares, Binding::ReadWrite, &push.offset_value)
                 : Arg(value, Binding::ReadWrite, &push.offset_value),
          {grad, Binding::ReadWrite, &push.offset_grad}},
         {static_cast<uint32_t>(mode), add_value, shares != nullptr}, push, {splits}, op);
  if (shares) record_reduce_partials(rec, *shares, splits, value, op, add_value);
}

void elementwise(Recording& rec, const char* op, Mode mode, const Tensor& pred,
                 const Tensor& target, const Tensor& value, const Tensor& grad, float weight) {
  check_common(op, pred, value, grad);
  expect_shape(op, "target", target, pred.shape);
  LossPushBlock push{pred.numel(), 1, pred.numel(), 0, 0, 0, 0, 1.0f, weight, 0.0f, 0};
  dispatch(rec, op, mode, false, pred, target, value, grad, push);
}

// mean(scale * (pred - constant)^2), written or added to value.
void squared_to(Recording& rec, const char* op, const Tensor& pred, float constant,
                const Tensor& value, const Tensor& grad, float scale, float weight,
                bool add_value) {
  check_common(op, pred, value, grad);
  LossPushBlock push{pred.numel(), 1, pred.numel(), 0, 0, 0, 0, scale, weight, constant, 0};
  dispatch(rec, op, Mode::SquaredTo, add_value, pred, pred, value, grad, push);
}

void expect_sequence(const char* op, const Tensor& pred, uint32_t min_time) {
  if (pred.rank() != 3 || pred.dim(2) < min_time)
    throw std::invalid_argument(std::string(op) + ": pred has shape " + pred.shape_string() +
                                ", expected N x C x T with T >= " + std::to_string(min_time));
}

}  // namespace

void record_l1_loss(Recording& rec, const Tensor& pred, const Tensor& target, const Tensor& value,
                    const Tensor& grad, float weight) {
  elementwise(rec, "l1_loss", Mode::L1, pred, target, value, grad, weight);
}

void record_mse_loss(Recording& rec, const Tensor& pred, const Tensor& target, const Tensor& value,
                     const Tensor& grad, float weight) {
  elementwise(rec, "mse_loss", Mode::Mse, pred, target, value, grad, weight);
}

void record_velocity_l1_loss(Recording& rec, const Tensor& pred, const Tensor& target,
                             const Tensor& value, const Tensor& grad, float weight) {
  const char* op = "velocity_l1_loss";
  expect_sequence(op, pred, 2);
  check_common(op, pred, value, grad);
  expect_shape(op, "target", target, pred.shape);
  uint32_t rows = pred.dim(0) * pred.dim(1), time = pred.dim(2);
  LossPushBlock push{pred.numel(), time, rows * (time - 1), 0, 0, 0, 0, 1.0f, weight, 0.0f, 0};
  dispatch(rec, op, Mode::VelocityL1, false, pred, target, value, grad, push);
}

void record_first_frame_l1_loss(Recording& rec, const Tensor& pred, const Tensor& target,
                                const Tensor& value, const Tensor& grad, float weight) {
  const char* op = "first_frame_l1_loss";
  expect_sequence(op, pred, 1);
  check_common(op, pred, value, grad);
  expect_shape(op, "target", target, {pred.dim(0), pred.dim(1)});
  uint32_t rows = pred.dim(0) * pred.dim(1);
  LossPushBlock push{rows, pred.dim(2), rows, 0, 0, 0, 0, 1.0f, weight, 0.0f, 0};
  dispatch(rec, op, Mode::FirstFrameL1, false, pred, target, value, grad, push);
}

void record_lsgan_generator_loss(Recording& rec, const Tensor& d_fake, const Tensor& value,
                                 const Tensor& grad_fake, float weight) {
  squared_to(rec, "lsgan_generator_loss", d_fake, 1.0f, value, grad_fake, 1.0f, weight, false);
}

void record_lsgan_discriminator_loss(Recording& rec, const Tensor& d_real, const Tensor& d_fake,
                                     const Tensor& value, const Tensor& grad_real,
                                     const Tensor& grad_fake, float weight) {
  // The real half writes the value, the fake half adds to it; the recorder orders the two.
  squared_to(rec, "lsgan_discriminator_loss", d_real, 1.0f, value, grad_real, 0.5f, weight, false);
  squared_to(rec, "lsgan_discriminator_loss", d_fake, 0.0f, value, grad_fake, 0.5f, weight, true);
}

}  // namespace vkg::nn
