#pragma once
// The training loop that `train` and the demo share: steps until a step limit, a time box or
// a stop request; generation-based validation every so many steps and at the last step; the
// checkpoint BestCheckpoint prefers saved where asked; a periodic checkpoint hook; one record
// per step for logs, charts and progress lines.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>

#include "gesture/trainer.h"

namespace vkg::gesture {

struct TrainingLimits {
  int64_t steps = 0;             // stop once the trainer has done this many (0: no limit)
  double minutes = 0;            // the time box (0: none), counted from the end of the first step
  int64_t validate_every = 100;  // 0: only the last step (and the first, when asked)
  bool validate_first = false;   // also validate step 1 (a curve that starts at the start)
  int64_t checkpoint_every = 0;  // on_checkpoint every so many steps (0: never)
};

struct TrainingRecord {
  int64_t step = 0;
  Dr2Losses losses;
  std::optional<ValidationL1> validation;  // on validation steps
  double windows_per_second = 0;           // since the previous validation (or the start)
};

struct TrainingHooks {
  std::function<void(const TrainingRecord&)> on_step;
  std::function<void(int64_t step)> on_checkpoint;
  std::function<bool()> stop;  // polled before each step
};

// Runs `trainer` within `limits`. Each validation is offered to `best`; when it is the best
// so far and `best_path` is not empty, the checkpoint is saved there. The last step is always
// validated, unless the run was stopped by `hooks.stop`.
void run_training(Trainer& trainer, const TrainingLimits& limits, BestCheckpoint& best,
                  const std::filesystem::path& best_path, const TrainingHooks& hooks);

}  // namespace vkg::gesture
