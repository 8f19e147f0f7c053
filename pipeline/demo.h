#pragma once
// `vkgesture demo`: the paper's whole data path on the built-in default, in one process.
//   procedural body -> synthetic speaker (espeak-ng speech + ground-truth motion; the last
//   clips held out, never seen by fitting or training) -> synthetic OpenPose keypoints with
//   noise, dropouts and glitches -> video fitting -> training on the *fitted* motion
//   (time-boxed) -> generation for the held-out speech -> videos, pictures, the evaluate
//   table against the ground truth and its baselines, report.md and index.html.
// Every size the demo chooses lives in DemoSettings, printed at the start and in the report.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fitting/synthetic_keypoints.h"
#include "gesture/trainer.h"
#include "metrics/evaluation.h"
#include "metrics/verdict.h"
#include "speaker/dataset.h"
#include "synthetic/synthetic.h"

namespace vkg::pipeline {

struct DemoSettings {
  std::string name;            // "full" or "quick"
  double speaker_minutes = 0;  // speech of the whole synthetic speaker, held-out clips included
  uint64_t speaker_seed = 3;
  int held_out_clips = 2;  // the last clips: for generation and evaluation only
  fitting::KeypointNoise keypoints{.noise_px = 2.0, .dropout = 0.05, .glitch = 0.02};
  double train_minutes = 0;  // the training's time box
  // A fixed number of steps instead of the time box (0: the box): a run that does not depend
  // on the machine's speed, whose generated motion is the same bit for bit for a given seed.
  int64_t train_steps = 0;
  int64_t validate_every = 0;
  // The synthetic speaker sits: its fitted translation moves only by the fit's jitter, which
  // would otherwise read as a standing speaker's weight shifts.
  speaker::Posture posture = speaker::Posture::Seated;
  // The train command's defaults (docs/metrics.md "Gesture quality: what was measured"): what a
  // user who runs `train --minutes 5` gets is what the demo shows.
  gesture::TrainOptions train;
  uint32_t video_size = 0, side_size = 0, msaa = 4;  // speech.mp4, each half of side-by-side

  static DemoSettings full();    // <= 10 minutes on 2 cores with lavapipe
  static DemoSettings quick();   // <= 2 minutes
  std::string describe() const;  // one line per setting
};

struct StageTime {
  std::string stage;
  double seconds = 0;
  std::string detail;
};

struct FitAccuracy {
  long long frames = 0;
  double median_px = 0;     // per-frame median reprojection to the noisy keypoints, median
  double joint_mm = 0;      // mean 3D error of the body joints, camera coordinates
  double aligned_mm = 0;    // the same after a similarity (Procrustes) alignment per frame
  double ms_per_frame = 0;  // fitting time (CPU, all workers together)
};

struct TrainingPoint {
  int64_t step = 0;
  double train_l1 = 0;        // mean of face, body and hands
  double validation_l1 = -1;  // -1 where not validated
};

struct DemoResult {
  std::vector<StageTime> stages;
  FitAccuracy fit;  // every clip, held-out ones included
  std::vector<TrainingPoint> curve;
  int64_t best_step = 0;  // the step of the checkpoint kept (gesture::BestCheckpoint)
  double mean_pose_validation_l1 = 0;
  double other_clip_validation_l1 =
      0;  // another clip's real motion: gesture::BestCheckpoint's gate
  // The held-out clips as vkgesture evaluate gives them: against their fitted motion (the
  // paper's protocol, its test motion is fitted from video too; the check uses this one) and
  // against the synthetic ground truth.
  metrics::EvaluationTable evaluation, evaluation_truth;
  std::vector<synthetic::ClipSummary> held_out;
  // What a viewer wants (metrics/verdict.h), judged against the synthetic ground truth.
  std::vector<metrics::VerdictLine> verdict;
  std::vector<std::filesystem::path> files;  // what a user opens, in order
  double total_seconds = 0;
};

using Progress = std::function<void(const std::string& line)>;

// Writes into `out` (created; refuses a folder that already holds a demo), all at once at the
// end: until then the files are in a folder beside it, removed on failure and on a signal.
DemoResult run_demo(const std::filesystem::path& out, const DemoSettings& settings,
                    const Progress& progress);

}  // namespace vkg::pipeline
