#include "gesture/reconstruction_step.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "nn/ops/loss.h"
#include "runtime/device.h"

namespace vkg::gesture {

ReconstructionStep::ReconstructionStep(Device& device, const Audio2Gestures& net,
                                       nn::ParameterStore& store, uint32_t batch,
                                       const ReconstructionOptions& options)
    : batch_(batch) {
  if (!store.allocated()) throw std::logic_error("reconstruction step: parameters not allocated");
  const Audio2GesturesConfig& c = net.config();
  rec_ = std::make_unique<Recording>(device);
  graph_ = std::make_unique<nn::Graph>(*rec_, nn::Pass::Train);
  nn::Graph& g = *graph_;
  g.zero_grads(store);
  features_ = g.input({batch, c.frames, c.features});
  pose_ = g.input({batch, c.pose()});
  target_ = g.input({batch, c.outputs(), c.frames});
  Audio2Gestures::Output out = net(g, features_, pose_);
  nn::Value all = nn::concat(g, {out.face, out.body, out.hands});
  loss_ = g.scratch({1});
  nn::record_l1_loss(*rec_, all.tensor, target_.tensor, loss_, g.grad_for_adding(all));
  g.backward();

  const uint64_t n = store.registry().trainable_floats();
  nn::Tensor params = store.trainable_values(), grads = store.grads();
  // The optimizer's state starts at zero once; every replayed step then carries it on.
  std::vector<float> zeros((options.optimizer == OptimizerKind::Adam ? 2 : 1) *
                           std::max<uint64_t>(n, 1));
  moments_ = std::make_unique<Buffer>(device, zeros.size() * 4);
  moments_->upload(std::span<const float>(zeros));
  if (options.optimizer == OptimizerKind::Adam) {
    adam_ = std::make_unique<nn::Adam>(device, options.adam);
    adam_->record(*rec_, params, grads, nn::Tensor(*moments_, {uint32_t(n)}),
                  nn::Tensor(*moments_, {uint32_t(n)}, uint32_t(n)));
  } else {
    sgd_ = std::make_unique<nn::Sgd>(device, options.sgd);
    sgd_->record(*rec_, params, grads,
                 options.sgd.momentum != 0 ? nn::Tensor(*moments_, {uint32_t(n)}) : nn::Tensor{});
  }
}

ReconstructionStep::~ReconstructionStep() = default;

double ReconstructionStep::run(std::span<const float> features, std::span<const float> initial_pose,
                               std::span<const float> target) {
  graph_->upload(features_.tensor, features);
  graph_->upload(pose_.tensor, initial_pose);
  graph_->upload(target_.tensor, target);
  if (adam_) adam_->advance();
  if (sgd_) sgd_->advance();
  rec_->submit();
  return graph_->download(loss_).at(0);
}

uint64_t ReconstructionStep::device_bytes() const {
  return graph_->activation_bytes() + (moments_ ? moments_->size() : 0);
}

}  // namespace vkg::gesture
