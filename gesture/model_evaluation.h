#pragma once
// What `evaluate --weights W --data DIR` scores: the checkpoint generates motion for the
// validation clips of DIR — split as its training run split them, from the seed its config
// records, so none of their frames was trained on — and each clip is paired with its real
// motion and speech for metrics::evaluate.
//
// Generated sets: the first starts every clip from the clip's own first real frame (as the
// trainer's validation does) and is also generated without seed Eq. 2 for the seam row; each
// further set starts from another training frame of the checkpoint (initial_pose(k - 1)), so
// the pairwise-L1 row measures how much the initial pose changes the motion.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "gesture/gesture_model.h"
#include "metrics/evaluation.h"

namespace vkg::gesture {

std::vector<metrics::EvaluationClip> generate_validation_clips(GestureModel& model,
                                                               const std::filesystem::path& data,
                                                               uint32_t sets = 1);

}  // namespace vkg::gesture
