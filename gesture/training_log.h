#pragma once
// The loss curve of a training run as CSV, one row per step (training losses; the validation
// L1 per part and the throughput on validated steps), as `train --log` and the demo's
// loss.csv write it. A resumed run continues the rows of the run it resumes.
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "gesture/training_loop.h"

namespace vkg::gesture {

class TrainingLog {
 public:
  static constexpr const char* kHeader =
      "step,face,body,hands,velocity,first_x,first_y,gan_generator,gan_discriminator,"
      "val_face,val_body,val_hands,windows_per_second";

  // The rows of the log at `path` up to and including `step`; a row that does not start with
  // a step number is dropped (not ours), a missing file gives none.
  static TrainingLog continued(const std::filesystem::path& path, int64_t step);

  void add(const TrainingRecord& record);
  const std::vector<std::string>& rows() const { return rows_; }
  void write(std::ostream& out) const;
  void write(const std::filesystem::path& path) const;  // atomically

 private:
  std::vector<std::string> rows_;
};

}  // namespace vkg::gesture
