// Trainer::validate measures what `generate` gives a user: each validation clip generated
// recurrently from its first frame (Eq. 2 and the post-filter included), against the clip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "gesture/generate.h"
#include "gesture/trainer.h"
#include "gesture/weights.h"
#include "io/safetensors.h"
#include "metrics/metrics.h"
#include "speaker/motion_vector.h"
#include "tests/body/procedural_fixture.h"
#include "tests/common/test_device.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::gesture {
namespace {

using testing_support::procedural_model;

// Four clips, two of them (of 200 and 300 frames: not whole windows) for validation.
const speaker::Dataset& dataset() {
  static const speaker::Dataset data = [] {
    auto dir = speaker::testing::fresh_dir("trainer_validation");
    for (uint32_t i = 0; i < 4; ++i) {
      speaker::testing::ClipSpec spec;
      spec.seed = 70 + i;
      spec.frames = 200 + 100 * int(i % 2);
      speaker::testing::write_clip(dir, "clip" + std::to_string(i), procedural_model(), spec);
    }
    return speaker::Dataset::load(dir, procedural_model(), {.validation_fraction = 0.5});
  }();
  return data;
}

struct Expected {
  double face = 0, body = 0, hands = 0, liveliness = 0, jitter = 0;
  metrics::SeamContinuity seams;
};

// What stands in for generation: the values for clip `index` of the dataset.
using Prediction = std::function<std::vector<float>(size_t index)>;

// The upper-body joints of normalised parameters, as metrics::evaluate poses them.
metrics::JointTrack joints(const speaker::Dataset& data, std::span<const float> normalised) {
  static const body::JointSubset subset = body::joint_subset(procedural_model());
  return metrics::joint_track(procedural_model(), subset,
                              speaker::decode_normalised(data.speaker(), normalised),
                              metrics::upper_body_joints());
}

// The same figures computed here from whole predicted clips: L1 per part over the normalised
// channels, liveliness and jitter as the verdict's L1div and jitter of the joints.
Expected expected(const speaker::Dataset& data, const Audio2GesturesConfig& c,
                  const Prediction& predict) {
  double sums[3] = {0, 0, 0}, l1div[2] = {0, 0}, jitter[2] = {0, 0};
  size_t frames = 0;
  metrics::SeamSamples seams;
  const uint32_t outputs = c.outputs();
  for (size_t index = 0; index < data.clips().size(); ++index) {
    const speaker::Clip& clip = data.clips()[index];
    if (!clip.validation) continue;
    const std::vector<float> y = predict(index);
    const size_t n = size_t(clip.frames);
    seams.append(metrics::seam_samples(y, int(outputs), metrics::inference_seams(clip.frames)));
    for (uint32_t ch = 0; ch < outputs; ++ch) {
      const int part = ch < c.face() ? 0 : ch < c.face() + c.body() ? 1 : 2;
      for (size_t t = 0; t < n; ++t)
        sums[part] += std::abs(double(y[t * outputs + ch]) - clip.params[t * outputs + ch]);
    }
    const metrics::JointTrack y_joints = joints(data, y), x_joints = joints(data, clip.params);
    l1div[0] += metrics::l1_div(y_joints) * double(n);
    l1div[1] += metrics::l1_div(x_joints) * double(n);
    jitter[0] += metrics::jitter(y_joints) * double(n);
    jitter[1] += metrics::jitter(x_joints) * double(n);
    frames += n;
  }
  return {sums[0] / (double(frames) * c.face()),
          sums[1] / (double(frames) * c.body()),
          sums[2] / (double(frames) * c.hands()),
          l1div[0] / l1div[1],
          jitter[0] / jitter[1],
          metrics::seam_continuity(seams)};
}

void expect_near(const ValidationL1& v, const Expected& e) {
  constexpr double kRelative = 1e-5;
  EXPECT_NEAR(v.face, e.face, kRelative * e.face);
  EXPECT_NEAR(v.body, e.body, kRelative * e.body);
  EXPECT_NEAR(v.hands, e.hands, kRelative * e.hands);
  EXPECT_NEAR(v.liveliness, e.liveliness, kRelative * e.liveliness + 1e-12);
  EXPECT_NEAR(v.jitter, e.jitter, kRelative * e.jitter + 1e-12);
  EXPECT_EQ(v.seams, e.seams.seams);
  EXPECT_EQ(v.seams_visible, e.seams.visible);
}

TEST(TrainerValidation, IsRecurrentGenerationOfEachValidationClip) {
  const speaker::Dataset& data = dataset();
  ASSERT_EQ(std::count_if(data.clips().begin(), data.clips().end(),
                          [](const speaker::Clip& c) { return c.validation; }),
            2);
  Device& device = testing_support::device();
  TrainOptions options;
  options.width = 16;
  options.batch = 4;
  options.gan = false;
  Trainer trainer(device, data, procedural_model(), options);
  for (int i = 0; i < 3; ++i) trainer.step();
  const ValidationL1 v = trainer.validate();
  EXPECT_EQ(v.clips, 2u);
  EXPECT_GT(v.seams, 0);  // clips of 200 and 300 frames are 2 and 3 windows

  // The same weights through the path `generate` takes: a checkpoint read back.
  const auto path = speaker::testing::fresh_dir("trainer_validation_weights") / "m.safetensors";
  trainer.save(path);
  const io::SafeTensors file = io::read_safetensors(path);
  nn::ParameterStore store;
  Audio2Gestures net(store, weights_config(file, path.string()));
  store.allocate(device, 0);
  load_generator_weights(file, store, path.string());
  Generator generator(device, net, store);
  const Expected e = expected(data, net.config(), [&](size_t index) {
    const speaker::Clip& clip = data.clips()[index];
    return generator
        .run(clip.features, uint32_t(clip.frames),
             std::span<const float>(clip.params.data() + net.config().face(), net.config().pose()))
        .values;
  });
  expect_near(v, e);
  EXPECT_GT(v.liveliness, 0.0);

  const ValidationL1 mean_pose = trainer.mean_pose_baseline();
  const Expected zero = expected(data, net.config(), [&](size_t index) {
    return std::vector<float>(data.clips()[index].params.size(), 0.0f);
  });
  EXPECT_NEAR(mean_pose.face, zero.face, 1e-9);
  EXPECT_NEAR(mean_pose.body, zero.body, 1e-9);
  EXPECT_NEAR(mean_pose.hands, zero.hands, 1e-9);
  EXPECT_NEAR(mean_pose.liveliness, 0.0, 1e-9);  // the mean pose holds still
  EXPECT_EQ(mean_pose.clips, 2u);

  // Another clip's real motion: the next clip of the dataset, repeated to the length. The
  // 300-frame validation clips take 200 frames of the next clip and its first 100 again.
  const ValidationL1 other = trainer.other_clip_baseline();
  const uint32_t width = net.config().outputs();
  const Expected unrelated = expected(data, net.config(), [&](size_t index) {
    const speaker::Clip& clip = data.clips()[index];
    const speaker::Clip& next = data.clips()[(index + 1) % data.clips().size()];
    std::vector<float> y;
    for (size_t t = 0; t < size_t(clip.frames); ++t) {
      const auto row = next.params.begin() + long((t % size_t(next.frames)) * width);
      y.insert(y.end(), row, row + width);
    }
    return y;
  });
  EXPECT_NEAR(other.face, unrelated.face, 1e-9);
  EXPECT_NEAR(other.body, unrelated.body, 1e-9);
  EXPECT_NEAR(other.hands, unrelated.hands, 1e-9);
  EXPECT_NEAR(other.liveliness, unrelated.liveliness, 1e-9 * unrelated.liveliness);
  EXPECT_EQ(other.clips, 2u);
  EXPECT_GT(other.mean(), mean_pose.mean());  // unrelated motion is further off than the mean
}

}  // namespace
}  // namespace vkg::gesture
