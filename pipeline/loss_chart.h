#pragma once
// The loss curve of a training log as a picture (`train --plot`, the demo's loss.png): the
// training L1 (mean of the three parts, and its 20-step moving average), the validation L1 per
// part, and each part's mean-pose baseline as a dashed line.
#include <filesystem>

#include "gesture/training_log.h"

namespace vkg::pipeline {

// False when the log has no step to show (nothing written).
bool write_loss_chart(const std::filesystem::path& path, const gesture::TrainingLog& log,
                      const gesture::ValidationL1& mean_pose);

}  // namespace vkg::pipeline
