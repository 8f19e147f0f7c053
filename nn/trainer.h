#pragma once
// Training the audio2gestures network on one speaker's dataset (DESIGN.md "Training"):
// each step draws N windows x and N other windows y of the training clips, adds the
// sequence-level noise of seed Eq. 1 (xi ~ N(0, sigma) per window, to the initial pose and
// to the target's pose channels as max(0, 1 - t/10) * xi, t from 0), and runs the recorded
// DR² step. What a step draws depends only on (seed, step), so a run resumed from a
// checkpoint continues exactly as an uninterrupted one.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "nn/audio2gestures.h"
#include "nn/checkpoint.h"
#include "nn/discriminator.h"
#include "nn/dr2_step.h"
#include "speaker/dataset.h"

namespace vkg::nn {

struct TrainOptions {
  uint32_t batch = 16;
  double sigma = 0.2;          // noise of Eq. 1, normalised units
  uint32_t noise_frames = 10;  // m of Eq. 1
  bool gan = true;
  double lr = 1e-4;
  uint64_t seed = 0;
  uint32_t width = 256;
  // The dataset's validation split (recorded in checkpoints so evaluate finds the same clips).
  double validation_fraction = speaker::DatasetOptions{}.validation_fraction;
  Dr2Options losses;  // weights; the optimizers' settings are filled from lr and gan
  std::string to_json() const;
  // A checkpoint's "vkgesture.config"; every value range-checked as the command line checks
  // it. Throws vkg::InputError naming `where` and the field.
  static TrainOptions from_json(const std::string& text, const std::string& where);
};

struct ValidationL1 {
  double face = 0, body = 0, hands = 0;  // mean |y - target| in normalised units
  size_t windows = 0;
};

class Trainer {
 public:
  Trainer(Device& device, const speaker::Dataset& data, const TrainOptions& options);
  ~Trainer();

  // Continues from a checkpoint of the same configuration (weights, optimizer state, step).
  void resume(const io::SafeTensors& checkpoint, const std::string& where);

  Dr2Losses step();
  int64_t steps_done() const { return steps_; }
  // Eval-mode outputs on every validation window from its clean first frame.
  ValidationL1 validate();
  // The mean-pose baseline on the same windows: |0 - target| in normalised units.
  ValidationL1 mean_pose_baseline() const;

  void save(const std::filesystem::path& path) const;
  const Audio2GesturesConfig& config() const { return config_; }
  uint64_t device_bytes() const;

 private:
  struct Validation;
  // One step's windows and noise, on the host, in the Dr2Batch layout.
  struct HostBatch {
    std::vector<float> features, params_x, params_y, pose_x, pose_y, target;
  };
  void draw_batch(int64_t step, HostBatch& batch) const;

  Device& device_;
  const speaker::Dataset& data_;
  TrainOptions options_;
  Audio2GesturesConfig config_;
  ParameterStore g_store_, d_store_;
  std::unique_ptr<Audio2Gestures> generator_;
  std::unique_ptr<PatchDiscriminator> discriminator_;
  std::unique_ptr<Dr2Step> step_;
  std::unique_ptr<Validation> validation_;
  int64_t steps_ = 0;
  // Two host batches: the step being run and the next one, drawn meanwhile.
  HostBatch batches_[2];
  int64_t prepared_ = -1;  // the step whose batch batches_[step % 2] holds, if any
};

}  // namespace vkg::nn
