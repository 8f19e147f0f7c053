// The recorded reconstruction step (train-step's contract) against the CPU reference: the
// loss, the BatchNorm running statistics and the parameters after SGD and Adam steps, on a
// narrow generator; and a replayed recording carrying the optimizer state from step to step.
#include "gesture/reconstruction_step.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/conformance.h"
#include "gesture/reference/audio2gestures.h"
#include "nn/reference/widen.h"
#include "tests/common/test_device.h"

namespace vkg::gesture {
namespace {

using conformance::random_floats;
using reference::Audio2GesturesReference;
using testing_support::device;

constexpr uint32_t kBatch = 2;

struct Problem {
  Audio2GesturesConfig config{.width = 16};
  std::vector<float> features = random_floats(kBatch * 128 * 29, 31, -2.0f, 2.0f);
  std::vector<float> pose = random_floats(kBatch * 59, 32, -1.0f, 1.0f);
  std::vector<float> target = random_floats(kBatch * 69 * 128, 33, -3.0f, 3.0f);
};

// One reference step: the loss, and the flat values after `update` moved the parameters by
// their gradient.
struct ReferenceStep {
  double loss = 0;
  std::vector<double> values, grads;
};

ReferenceStep reference_step(const nn::ParameterRegistry& r, std::span<const float> flat,
                             const Problem& p) {
  Audio2GesturesReference ref(r, flat, p.config, true);
  auto out = ref.forward(nn::reference::widen(p.features), nn::reference::widen(p.pose), kBatch);
  // The target is face ‖ body ‖ hands per window; dL/dy = sign(y - target) / count.
  const double count = double(kBatch) * 69 * 128;
  ReferenceStep step;
  Audio2GesturesReference::Output grad{std::vector<double>(out.face.size()),
                                       std::vector<double>(out.body.size()),
                                       std::vector<double>(out.hands.size())};
  const std::pair<std::vector<double>*, std::vector<double>*> parts[] = {
      {&out.face, &grad.face}, {&out.body, &grad.body}, {&out.hands, &grad.hands}};
  uint32_t channel = 0;
  for (auto [y, dy] : parts) {
    uint32_t channels = uint32_t(y->size() / (kBatch * 128));
    for (uint32_t n = 0; n < kBatch; ++n)
      for (uint32_t c = 0; c < channels; ++c)
        for (uint32_t t = 0; t < 128; ++t) {
          size_t at = (size_t(n) * channels + c) * 128 + t;
          double d = (*y)[at] - p.target[(size_t(n) * 69 + channel + c) * 128 + t];
          step.loss += std::abs(d) / count;
          (*dy)[at] = (d > 0) - (d < 0);
          (*dy)[at] /= count;
        }
    channel += channels;
  }
  step.grads = ref.backward(grad);
  step.values = ref.values();
  return step;
}

double worst_relative(std::span<const float> got, std::span<const double> want) {
  double worst = 0, scale = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    worst = std::max(worst, std::abs(double(got[i]) - want[i]));
    scale = std::max(scale, std::abs(want[i]));
  }
  return worst / scale;
}

TEST(ReconstructionStep, SgdStepsMatchTheReferenceAndReplay) {
  Problem p;
  nn::ParameterStore store;
  Audio2Gestures net(store, p.config);
  store.allocate(device(), 4);
  ReconstructionOptions options;
  options.optimizer = OptimizerKind::Sgd;
  options.sgd.lr = 0.05;
  ReconstructionStep step(device(), net, store, kBatch, options);

  for (int s = 0; s < 2; ++s) {  // the second submit replays the same recording
    std::vector<float> before = store.download();
    ReferenceStep want = reference_step(store.registry(), before, p);
    double loss = step.run(p.features, p.pose, p.target);
    EXPECT_NEAR(loss, want.loss, 1e-6 * want.loss) << "step " << s;
    std::vector<float> after = store.download();
    std::vector<double> expected = want.values;  // running statistics updated by the forward
    for (uint64_t i = 0; i < store.registry().trainable_floats(); ++i)
      expected[i] -= options.sgd.lr * want.grads[i];
    // The update is tiny next to the values: compare the change itself.
    std::vector<float> moved(after.size());
    std::vector<double> want_moved(after.size());
    for (size_t i = 0; i < after.size(); ++i) {
      moved[i] = after[i] - before[i];
      want_moved[i] = expected[i] - before[i];
    }
    EXPECT_LT(worst_relative(moved, want_moved), 1e-4) << "step " << s;
  }
}

TEST(ReconstructionStep, AdamFirstStepMovesEachParameterByTheLearningRate) {
  Problem p;
  nn::ParameterStore store;
  Audio2Gestures net(store, p.config);
  store.allocate(device(), 5);
  ReconstructionOptions options;
  options.adam.lr = 1e-3;
  ReconstructionStep step(device(), net, store, kBatch, options);
  std::vector<float> before = store.download();
  ReferenceStep want = reference_step(store.registry(), before, p);
  step.run(p.features, p.pose, p.target);
  std::vector<float> after = store.download();
  // Adam's first step: m̂ = g, v̂ = g², so the move is lr * g / (|g| + eps). Where g is
  // near eps the move is steep in g: d(move)/dg = lr * eps / (|g| + eps)^2, so the GPU's
  // gradient error (1e-5 of the tensor's largest gradient, as the narrow network's check
  // holds it to) is carried through that slope.
  const double lr = options.adam.lr, eps = options.adam.eps;
  size_t checked = 0;
  for (const auto& info : store.registry().all()) {
    if (info.role != nn::Role::Trainable) continue;
    double scale = 0;
    for (uint64_t i = 0; i < info.numel(); ++i)
      scale = std::max(scale, std::abs(want.grads[info.offset + i]));
    for (uint64_t i = 0; i < info.numel(); ++i) {
      uint64_t at = info.offset + i;
      double g = want.grads[at];
      double expected = -lr * g / (std::abs(g) + eps);
      double slope = lr * eps / ((std::abs(g) + eps) * (std::abs(g) + eps));
      // ... plus the float rounding of the stored result (an ulp of the value moved).
      double stored = 1.2e-7 * std::max(std::abs(after[at]), std::abs(before[at]));
      double tolerance = 1e-5 * std::abs(expected) + slope * 1e-5 * scale + stored;
      ASSERT_NEAR(double(after[at]) - before[at], expected, tolerance)
          << info.name << "[" << i << "], gradient " << g;
      ++checked;
    }
  }
  EXPECT_EQ(checked, store.registry().trainable_count());
}

}  // namespace
}  // namespace vkg::gesture
