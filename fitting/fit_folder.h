#pragma once
// A video's keypoint folder to motion, as `fit` and the demo run it: the OpenPose frames are
// read and one person is tracked through them, each frame is fitted by the VideoFitter in
// order (the temporal terms need the previous frame), and the fits become a motion smoothed
// over time.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include "body/model.h"
#include "body/motion.h"
#include "fitting/fitter.h"
#include "fitting/openpose.h"
#include "fitting/smooth_motion.h"

namespace vkg::fitting {

struct FolderFitOptions {
  FitOptions fit;
  int person = -1;  // people[N] of the first frame with people to start the track at; -1: best
  double frame_rate = 30;
  MotionSmoothing smoothing;
  // After each frame's fit: frames done, frames in all, that frame's fit.
  std::function<void(size_t, size_t, const FrameFit&)> on_frame;
};

struct FolderFit {
  std::vector<KeypointFrame> frames;  // as read, one per file
  std::vector<FrameFit> fits;         // one per frame, before the smoothing
  body::Motion motion;                // the fits smoothed over time
  double seconds = 0;                 // fitting time of all frames
};

// Throws vkg::InputError naming the folder when no frame holds a person.
FolderFit fit_keypoint_folder(const body::Model& model, const std::filesystem::path& folder,
                              const FolderFitOptions& options);

}  // namespace vkg::fitting
