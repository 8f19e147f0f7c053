#pragma once
// OpenPose keypoints drawn over a render (fitting QA, the supplement's Figure 3): the
// BODY_25 skeleton, both hands and the face of one person, as fitting/openpose.h reads and
// tracks them.
#include "fitting/openpose.h"
#include "render/pictures.h"

namespace vkg::render {

// Draws the limbs between points both seen with confidence > 0.1 and every such point.
void draw_keypoints(Picture& frame, const fitting::PersonKeypoints& person);

}  // namespace vkg::render
