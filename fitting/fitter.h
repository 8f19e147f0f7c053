#pragma once
// The video fitter: SMPLify-X on OpenPose keypoints with the seed's three changes for video
// (section 2.2): after the first frame the body shape and global orientation are the first
// frame's (held constant in the problem), the motion terms omega (|b - b'|^2 + |h_l - h_l'|^2
// + |h_r - h_r'|^2) tie body and hand pose to the previous frame, and each frame starts
// from the previous result. Beyond the paper, foot contact: where a foot's BODY_25 toe and
// heel points have been still for a few frames, the 3D velocity of its toe and heel joints is
// penalised, so a standing speaker's feet stay planted.
#include <array>
#include <deque>
#include <optional>
#include <vector>

#include "body/model.h"
#include "body/motion.h"
#include "fitting/camera.h"
#include "fitting/joint_jacobian.h"
#include "fitting/keypoint_cost.h"
#include "fitting/openpose.h"
#include "fitting/priors.h"

namespace vkg::fitting {

struct FitOptions {
  Camera camera;
  bool temporal = true;  // false: every frame from scratch, no motion terms (plain SMPLify-X)
  bool feet = true;      // foot contact terms where the foot keypoints are still
  // The body-pose prior's legs (priors.h), which hold wherever the keypoints do not show
  // the legs: a speaker framed from the hips up keeps this posture.
  Posture posture = Posture::Standing;
  double motion_weight = kMotionWeight;
  double feet_weight = 1000.0;  // residual per metre of toe/heel displacement
  int feet_window = 5;          // frames a foot's points must have been still
  double feet_still = 0.01;     // still: within this fraction of the larger image side
  // Temporal fits only: a keypoint farther than this fraction of the larger image side from
  // both the previous fit's projection and the previous frame's detection is taken for a
  // wrong detection and left out of that frame (a warm start would otherwise stay stuck
  // wherever a glitch dragged the limb, out of reach of Geman-McClure's flat tails).
  double jump_gate = 0.1;
  int stage_iterations = 30;  // per stage of a from-scratch fit
  int frame_iterations = 20;  // a warm-started frame
};

struct Reprojection {
  int points = 0;                        // keypoints with confidence > 0 that map to a joint
  double median = 0, mean = 0, max = 0;  // pixels
};

struct FrameFit {
  FrameVariables variables;
  std::vector<double> joints;  // 127 x 3, camera coordinates
  Reprojection reprojection;
  std::array<bool, 2> planted{};  // left, right foot held by the contact terms
  bool fitted = false;            // false: too few keypoints to place the camera yet
  double seconds = 0;
};

// Pixel distances between the projected joints and every confident keypoint that maps to one.
std::vector<double> reprojection_distances(const std::vector<double>& joints,
                                           const PersonKeypoints& keypoints, const Camera& camera);
Reprojection summarize(std::vector<double> distances);

class VideoFitter {
 public:
  VideoFitter(const body::Model& model, FitOptions options);
  // Fits the next frame of the video.
  FrameFit fit(const PersonKeypoints& keypoints);
  const JointJacobian& jacobian() const { return jacobian_; }

 private:
  std::optional<FrameVariables> fit_from_scratch(const PersonKeypoints& kp,
                                                 const std::vector<StillTarget>& still);
  double place_camera(const PersonKeypoints& kp, FrameVariables& v);
  void solve(const PersonKeypoints& kp, const StageWeights& w, FrameVariables& v, bool held_shape,
             const FrameVariables* previous, const std::vector<StillTarget>& still, int iterations);
  std::vector<StillTarget> still_feet(std::array<bool, 2>& planted) const;
  std::vector<double> joints_of(const FrameVariables& v) const;
  PersonKeypoints without_jumps(const PersonKeypoints& kp, const PersonKeypoints& before) const;

  const body::Model& model_;
  FitOptions options_;
  BodyPosePrior prior_;
  JointJacobian jacobian_;
  double data_weight_;
  std::optional<FrameFit> previous_;
  std::deque<PersonKeypoints> history_;  // the last feet_window frames, this one included
};

// The motion file layout: poses with absolute hands (mean added), trans = the body's
// translation in camera coordinates, the first fitted frame's betas (the file holds one
// shape; a --no-temporal fit has one per frame and this keeps the first), expressions.
body::Motion to_motion(const body::Model& model, const std::vector<FrameFit>& fits,
                       double frame_rate = 30.0);

}  // namespace vkg::fitting
