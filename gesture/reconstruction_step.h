#pragma once
// One reconstruction training step of the generator, recorded once and replayed: the
// `train-step` contract (issue 11) — BatchNorm in training mode, the plain mean absolute
// error over all N x outputs x frames values of face ‖ body ‖ hands against a target (no
// noise, velocity, first-frame or adversarial terms), the backward pass and one optimizer
// step. A step writes its batch into the recording's input tensors and submits.
#include <memory>
#include <span>

#include "gesture/audio2gestures.h"
#include "nn/ops/optimizer.h"

namespace vkg::gesture {

enum class OptimizerKind { Sgd, Adam };

struct ReconstructionOptions {
  OptimizerKind optimizer = OptimizerKind::Adam;
  nn::AdamOptions adam;
  nn::SgdOptions sgd;
};

class ReconstructionStep {
 public:
  ReconstructionStep(Device& device, const Audio2Gestures& net, nn::ParameterStore& store,
                     uint32_t batch, const ReconstructionOptions& options);
  ~ReconstructionStep();
  ReconstructionStep(const ReconstructionStep&) = delete;
  ReconstructionStep& operator=(const ReconstructionStep&) = delete;

  // features N x frames x 29, initial_pose N x pose(), target N x outputs() x frames.
  // Returns the step's loss (before its update).
  double run(std::span<const float> features, std::span<const float> initial_pose,
             std::span<const float> target);
  uint32_t batch() const { return batch_; }
  Recording& recording() { return *rec_; }
  // Device bytes of the step's activations, gradients and optimizer state.
  uint64_t device_bytes() const;

 private:
  uint32_t batch_;
  std::unique_ptr<Recording> rec_;
  std::unique_ptr<nn::Graph> graph_;
  std::unique_ptr<nn::Adam> adam_;
  std::unique_ptr<nn::Sgd> sgd_;
  std::unique_ptr<Buffer> moments_;  // Adam's m and v, or SGD's momentum buffer
  nn::Value features_, pose_, target_;
  nn::Tensor loss_;
};

}  // namespace vkg::gesture
