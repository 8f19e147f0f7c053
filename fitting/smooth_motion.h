#pragma once
// Smoothing a fitted video's motion over time. Keypoints from a detector are noisy from frame
// to frame, and the seed's fitter (fitter.h) only pulls each frame towards the one before, so
// its motion keeps jitter no real speaker has, and a network trained on it learns that jitter. A
// Savitzky-Golay filter (body/savitzky_golay.h) over the whole fitted sequence takes it out,
// looking at later frames as a per-frame fit cannot: rotations as unit quaternions (each joint's
// sign kept on the previous frame's side, so the filter never averages q with -q, then normalised),
// translation and expressions as they are. The shape is left alone.
#include "body/motion.h"

namespace vkg::fitting {

// 15 frames (half a second at 30 fps), cubic: long enough to take out most of the jitter and
// velocity error, short enough not to flatten the loudness-driven expressions as a longer
// window does (docs/fitting.md "Smoothing over time" has the measurements).
struct MotionSmoothing {
  int window = 15;  // odd frames; 0: no smoothing
  int order = 3;
};

// `motion` filtered; unchanged when window is 0 or the motion is shorter than a window.
body::Motion smooth_motion(const body::Motion& motion, const MotionSmoothing& smoothing);

}  // namespace vkg::fitting
