#pragma once
// Smoothing a fitted video's motion over time. Keypoints from a detector are noisy from frame
// to frame, and the seed's fitter (fitter.h) only pulls each frame towards the one before, so
// its motion keeps jitter no real speaker has (the demo's fit: 9.5 times the true motion's); a
// network trained on it learns that jitter. A Savitzky-Golay filter (body/savitzky_golay.h)
// over the whole fitted sequence takes it out, looking at later frames as a per-frame fit
// cannot: rotations as unit quaternions (each joint's sign kept on the previous frame's side,
// so the filter never averages q with -q, then normalised), translation and expressions as
// they are. The shape is left alone.
#include "body/motion.h"

namespace vkg::fitting {

// 15 frames (half a second at 30 fps), cubic: on the demo's fitted clips (fit at seed 3,
// against their truth) the jitter falls from 8.9 to 1.3 times the true motion's and the
// velocity error from 1575 to 693 mm/s, while the joint error stays at 381 mm (window 9,
// quadratic: 2.2x, 792 mm/s; 21, cubic: 0.9x, 618 mm/s, but the face vertex MSE up from 2.5
// to 3.4 mm^2 as the loudness-driven expressions are flattened).
struct MotionSmoothing {
  int window = 15;  // odd frames; 0: no smoothing
  int order = 3;
};

// `motion` filtered; unchanged when window is 0 or the motion is shorter than a window.
body::Motion smooth_motion(const body::Motion& motion, const MotionSmoothing& smoothing);

}  // namespace vkg::fitting
