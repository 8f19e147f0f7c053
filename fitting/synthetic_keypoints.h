#pragma once
// Synthetic OpenPose keypoints from a motion, for tests, benchmarks and the demo: the 127
// joints projected through the camera onto BODY_25, both hands and face points 17..67
// (the face contour and pupils have no SMPL-X joint and stay at zero confidence), with
// Gaussian pixel noise, missing detections and OpenPose-like glitches (a whole limb jumping
// far away with high confidence). Reproducible for a seed.
#include <cstdint>
#include <vector>

#include "body/model.h"
#include "body/motion.h"
#include "fitting/camera.h"
#include "fitting/openpose.h"

namespace vkg::fitting {

struct KeypointNoise {
  double noise_px = 0.0;   // standard deviation of the Gaussian pixel noise
  double dropout = 0.0;    // probability that a point is missing (0, 0, 0)
  double glitch = 0.0;     // probability per frame that one limb is detected far off
  double glitch_px = 250;  // how far a glitched limb jumps (at least; up to twice that)
  uint32_t seed = 1;
};

// One person per frame. Confidences are uniform in [0.6, 0.95] for seen points, 0.9 for a
// glitched limb's; points outside the image are missing.
std::vector<PersonKeypoints> synthetic_keypoints(const body::Model& model,
                                                 const body::Motion& motion, const Camera& camera,
                                                 const KeypointNoise& noise);

// The same points without noise, from posed joints (127 x 3, camera coordinates).
PersonKeypoints project_joints(const std::vector<double>& joints, const Camera& camera);

// A scripted speaking motion until a synthetic speaker exists: a person facing the camera at
// `depth` metres, legs still, with smooth random-ish sums of sines on the spine, neck, head,
// arms, jaw, hands (12 PCA coefficients each, mean added) and expression, of the given
// shape. Elbows bend the way the bending prior expects. `sway`: the body's translation also
// drifts a few centimetres (the feet then move with it).
body::Motion speaking_motion(const body::Model& model, int frames, uint32_t seed,
                             double depth = 9.0, bool sway = false);

}  // namespace vkg::fitting
