#pragma once
// Adam and SGD over flat buffers (parameters, gradients, moments), one dispatch each,
// with torch.optim semantics.
//
// Replaying one recorded step: push constants are baked into the command buffer, so the
// step count (and everything that depends on it: Adam's bias corrections, SGD's first-step
// momentum rule, the learning rate) cannot travel there. Each optimizer owns a tiny
// host-visible, mapped buffer holding them instead; advance() moves to the next step and
// writes it, and the training loop calls it before every submit, next to writing the batch
// into mapped memory. The bias corrections are computed on the host in double. A dispatch
// that runs before the first advance() (step 0) changes nothing. A recording holding an
// optimizer's dispatch reads its step buffer: keep the optimizer alive while it is used.
#include "nn/tensor.h"
#include "runtime/buffer.h"

namespace vkg::nn {

// Hyperparameters are doubles, as PyTorch's Python floats: 1 - beta is formed in double
// before it is rounded to the kernel's float, so 1 - 0.999 is 0.001 to float precision.
struct AdamOptions {
  double lr = 1e-3;
  double beta1 = 0.9, beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;  // L2: added to the gradient, as torch.optim.Adam (not AdamW)
};

class Adam {
 public:
  Adam(Device& device, const AdamOptions& options);

  // params -= Adam step from grads; m and v (the moments, params' size, zero before step 1)
  // are updated in place. All four are flat views of equal size.
  void record(Recording& rec, const Tensor& params, const Tensor& grads, const Tensor& m,
              const Tensor& v) const;
  // Moves to the next step (the first call makes step 1) and writes it for the recording.
  void advance();
  // Resuming: the next advance() makes step `completed + 1`.
  void set_completed_steps(uint32_t completed);
  uint32_t step() const { return step_; }
  void set_lr(double lr) { options_.lr = lr; }
  const AdamOptions& options() const { return options_; }

 private:
  AdamOptions options_;
  uint32_t step_ = 0;
  Buffer state_;
};

// torch.optim.SGD with dampening 0 and without Nesterov momentum (their defaults).
struct SgdOptions {
  double lr = 1e-2;
  double momentum = 0.0;  // b = momentum * b + g (b = g on the first step); 0: no buffer
  double weight_decay = 0.0;
};

class Sgd {
 public:
  Sgd(Device& device, const SgdOptions& options);

  // params -= lr * (momentum buffer or gradient). `buffer` (params' size) is needed only with
  // momentum; pass an empty Tensor otherwise.
  void record(Recording& rec, const Tensor& params, const Tensor& grads,
              const Tensor& buffer = {}) const;
  void advance();
  void set_completed_steps(uint32_t completed);
  uint32_t step() const { return step_; }
  void set_lr(double lr) { options_.lr = lr; }
  const SgdOptions& options() const { return options_; }

 private:
  SgdOptions options_;
  uint32_t step_ = 0;
  Buffer state_;
};

}  // namespace vkg::nn
