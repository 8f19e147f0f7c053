#include "nn/ops/optimizer.h"

#include <cmath>
#include <cstring>

#include "nn/ops/launch.h"
#include "runtime/device.h"
#include "shaders/common/adam_push.h"
#include "shaders/common/sgd_push.h"

namespace vkg::nn {
namespace {

// The Step blocks of adam.comp and sgd.comp.
struct AdamStep {
  uint32_t t;
  float step_size;              // lr / (1 - beta1^t)
  float bias_correction2_sqrt;  // sqrt(1 - beta2^t)
};
struct SgdStep {
  uint32_t t;
  float lr;
};

void expect_same(const char* op, const Tensor& params, const char* name, const Tensor& t) {
  if (t.buffer == nullptr || t.numel() != params.numel())
    throw std::invalid_argument(std::string(op) + ": " + name + " has " +
                                (t.buffer ? std::to_string(t.numel()) : "no") +
                                " elements, params has " + std::to_string(params.numel()));
}

template <typename Step>
void write_step(Buffer& state, const Step& step) {
  std::memcpy(state.data(), &step, sizeof(step));
}

}  // namespace

Adam::Adam(Device& device, const AdamOptions& options)
    : options_(options), state_(device, sizeof(AdamStep), MemoryUse::Host) {
  write_step(state_, AdamStep{0, 0.0f, 1.0f});
}

void Adam::record(Recording& rec, const Tensor& params, const Tensor& grads, const Tensor& m,
                  const Tensor& v) const {
  expect_same("adam", params, "grads", grads);
  expect_same("adam", params, "m", m);
  expect_same("adam", params, "v", v);
  const AdamOptions& o = options_;
  shader::AdamPush push{params.numel(),
                        0,
                        0,
                        0,
                        0,
                        0,
                        0,
                        0,
                        float(o.beta1),
                        float(1 - o.beta1),
                        float(o.beta2),
                        float(1 - o.beta2),
                        float(o.eps),
                        float(o.weight_decay)};
  using B = Binding;
  launch(rec, "adam.comp",
         {{params, B::Write, &push.offset_param},
          {grads, B::TexelFloat4, &push.offset_grad},
          {m, B::Write, &push.offset_m},
          {v, B::Write, &push.offset_v},
          {state_, B::Read},
          {params, B::TexelFloat4, &push.offset_param_in},
          {m, B::TexelFloat4, &push.offset_m_in},
          {v, B::TexelFloat4, &push.offset_v_in}},
         {}, push, grid_stride_groups(rec.device(), params.numel()), "adam");
}

void Adam::advance() {
  ++step_;
  double bc1 = 1.0 - std::pow(options_.beta1, double(step_));
  double bc2 = 1.0 - std::pow(options_.beta2, double(step_));
  write_step(state_, AdamStep{step_, float(options_.lr / bc1), float(std::sqrt(bc2))});
}

void Adam::set_completed_steps(uint32_t completed) {
  step_ = completed;
}

Sgd::Sgd(Device& device, const SgdOptions& options)
    : options_(options), state_(device, sizeof(SgdStep), MemoryUse::Host) {
  write_step(state_, SgdStep{0, 0.0f});
}

void Sgd::record(Recording& rec, const Tensor& params, const Tensor& grads,
                 const Tensor& buffer) const {
  expect_same("sgd", params, "grads", grads);
  bool momentum = options_.momentum != 0.0;
  if (momentum) expect_same("sgd", params, "momentum buffer", buffer);
  // Without momentum the buffer binding is unused (launch() binds a stand-in).
  shader::SgdPush push{
      params.numel(), 0, 0, 0, float(options_.momentum), float(options_.weight_decay)};
  using B = Binding;
  launch(rec, "sgd.comp",
         {{params, B::ReadWrite, &push.offset_param},
          {grads, B::TexelFloat, &push.offset_grad},
          {momentum ? buffer : Tensor(), B::ReadWrite, &push.offset_buf},
          {state_, B::Read}},
         {momentum}, push, grid_stride_groups(rec.device(), params.numel()), "sgd");
}

void Sgd::advance() {
  ++step_;
  write_step(state_, SgdStep{step_, float(options_.lr)});
}

void Sgd::set_completed_steps(uint32_t completed) {
  step_ = completed;
}

}  // namespace vkg::nn
