#pragma once
// A motion at another frame rate: frame t of the result is the instant t / fps, taken between
// the two nearest source frames, rotations by quaternion slerp (per joint, shortest arc),
// translation and expressions linearly; instants past the last source frame hold it. The clip
// keeps its duration: round(frames * fps / frame_rate) frames.
#include "body/motion.h"

namespace vkg::speaker {

body::Motion resample_motion(const body::Motion& motion, double fps);

}  // namespace vkg::speaker
