#pragma once
// One DR² training step's windows and noise, drawn on the host (docs/design.md "Training").
// N windows x and N other windows y of the training clips (at the dataset's window starts, or
// at any frame: BatchNoise::any_start); per window the noise of seed
// Eq. 1, xi ~ N(0, sigma) on every pose channel, added to the initial pose and to the pose
// channels of the window's sequence as max(0, 1 - t/m) * xi (t from 0), so each sequence
// starts at its noised initial pose and returns to the real motion over m frames:
//   target_x = P_x with xi_x      (the paired branch's L1 target; initial pose pose_x)
//   real_y   = P_y with xi_y      (the discriminator's real windows; initial pose pose_y)
// The unpaired branch generates from (audio_x, pose_y), so the discriminator compares two
// sequences that both start at a noised pose: the 10-frame transient is no cue to realism.
// Face channels get no noise (the pose P is body ‖ hands). What a step draws depends only on
// (seed, step).
#include <cstdint>
#include <vector>

#include "gesture/audio2gestures.h"
#include "speaker/dataset.h"

namespace vkg::gesture {

struct BatchNoise {
  double sigma = 0.2;          // normalised units
  uint32_t noise_frames = 10;  // m of Eq. 1
  // Windows start at any frame of a training clip (each start equally likely) rather than at
  // the dataset's strided starts: many more distinct windows from the same minutes.
  bool any_start = false;
};

struct TrainingBatch {
  std::vector<float> features;            // N x frames x features: x's speech
  std::vector<float> params_x, params_y;  // N x outputs x frames, as the clips hold them
  std::vector<float> pose_x, pose_y;      // N x pose, noised
  std::vector<float> target_x, real_y;    // N x outputs x frames, pose channels noised
};

void draw_training_batch(const speaker::Dataset& data, const Audio2GesturesConfig& config,
                         uint32_t windows, const BatchNoise& noise, uint64_t seed, int64_t step,
                         TrainingBatch& batch);

}  // namespace vkg::gesture
