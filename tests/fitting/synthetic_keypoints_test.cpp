// Synthetic keypoints: the projection itself, then noise, dropouts and glitches at their rates,
// reproducibly.
#include "fitting/synthetic_keypoints.h"

#include <gtest/gtest.h>

#include <cmath>

#include "body/lbs_joints.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::fitting {
namespace {

using testing_support::procedural_model;

const Camera kCamera{5000, 1080, 1080};

TEST(SyntheticKeypoints, NoiseFreePointsAreTheProjectedJoints) {
  const body::Model& m = procedural_model();
  const body::Motion motion = speaking_motion(m, 3, 1);
  const auto kp = synthetic_keypoints(m, motion, kCamera, {});
  const auto joints = body::posed_joints(m, body::joint_subset(m), motion.frame(m, 2));
  const double* X = joints.data() + 3 * 21;  // right wrist = BODY_25 point 4
  EXPECT_NEAR(kp[2].body[3 * 4], 5000 * X[0] / X[2] + 540, 1e-9);
  EXPECT_NEAR(kp[2].body[3 * 4 + 1], 5000 * X[1] / X[2] + 540, 1e-9);
  // Every mapped point is seen and inside the image; the face contour and pupils are not.
  for (int i = 0; i < kBodyPoints; ++i) EXPECT_GT(kp[0].body[3 * i + 2], 0.5) << i;
  for (int i = 0; i < kHandPoints; ++i) EXPECT_GT(kp[0].left_hand[3 * i + 2], 0.5) << i;
  for (int i = 0; i < kFacePoints; ++i)
    EXPECT_EQ(kp[0].face[3 * i + 2] > 0, i >= 17 && i < 68) << i;
}

TEST(SyntheticKeypoints, NoiseDropoutsAndGlitchesAtTheirRates) {
  const body::Model& m = procedural_model();
  const body::Motion motion = speaking_motion(m, 200, 2);
  const auto clean = synthetic_keypoints(m, motion, kCamera, {});
  const KeypointNoise noise{.noise_px = 2.0, .dropout = 0.1, .glitch = 0.2, .seed = 9};
  const auto noisy = synthetic_keypoints(m, motion, kCamera, noise);
  const auto again = synthetic_keypoints(m, motion, kCamera, noise);
  double sum2 = 0;
  int seen = 0, missing = 0, near = 0, glitched_frames = 0;
  for (size_t t = 0; t < clean.size(); ++t) {
    EXPECT_EQ(noisy[t].body, again[t].body);
    bool far = false;
    for (int i = 0; i < kBodyPoints; ++i) {
      const double* a = clean[t].body.data() + 3 * i;
      const double* b = noisy[t].body.data() + 3 * i;
      if (b[2] == 0) {
        ++missing;
        continue;
      }
      ++seen;
      const double d = std::hypot(a[0] - b[0], a[1] - b[1]);
      if (d > 200) {
        far = true;
        continue;
      }
      sum2 += (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
      ++near;
    }
    glitched_frames += far;
  }
  EXPECT_NEAR(std::sqrt(sum2 / (2 * near)), 2.0, 0.15);
  EXPECT_NEAR(double(missing) / (missing + seen), 0.1, 0.02);
  EXPECT_NEAR(glitched_frames / 200.0, 0.2, 0.07);
}

}  // namespace
}  // namespace vkg::fitting
