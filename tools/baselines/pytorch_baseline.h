#pragma once
// The model rows' baseline: python/pytorch_baseline.py (the same network in PyTorch on the
// CPU) run once per run of vkgesture-baselines through the first Python interpreter that
// imports torch. Torch is no dependency: without it the figures are absent and `note` says why.
#include <string>

namespace vkg::bench {

struct PytorchFigures {
  bool measured = false;
  std::string note;  // why nothing was measured, or the interpreter, torch version and threads
  double train_step_seconds = 0, train_windows_per_s = 0;
  double inference_window_seconds = 0, inference_windows_per_s = 0;
};

// Runs `script` on the first call (with torch.set_num_threads equal to lavapipe's thread
// count: LP_NUM_THREADS, or every core), then returns the same figures.
const PytorchFigures& pytorch_figures(const std::string& script);

}  // namespace vkg::bench
