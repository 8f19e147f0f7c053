#pragma once
// The numbers co-speech gesture research judges generated motion by, as plain functions of
// parameter arrays (the network's vectors, normalised: layout.h), joint tracks
// (kinematics.h) and speech events given as times, so each can be tested on hand-made cases.
// Definitions:
//   part L1          mean |ref - gen| over frames and a part's channels (face / body =
//                    latent + jaw [+ translation] / hands; pose = body and hands), in
//                    normalised units.
//   joint error      mean Euclidean distance of corresponding joints, millimetres.
//   velocity error   mean Euclidean distance of joint velocities (first differences x fps), mm/s.
//   motion beats     local minima of the mean joint speed (central differences) whose neighbourhood
//   (kBeatReach
//                    frames each side) rises at least `threshold` m/s above them on both
//                    sides: the stops that end strokes, not the stillness of rest.
//   beat consistency (1/|A|) sum over audio beats a of exp(-min_m (a - m)^2 / (2 sigma^2)),
//                    sigma = kBeatSigma = 0.3 s as docs/references.md gives it (0 with no motion
//                    beat, undefined with no audio beat).
//   beat hits        the fraction of audio beats with a motion beat within +-100 ms.
//   L1 variance      mean |p_t - mean_t p| over frames and channels: zero for a still motion.
//   L1div            EMAGE's diversity: per frame the sum over the tracked joints' coordinates
//                    of |x_t - mean_t x| (metres), averaged over frames.
//   joint beats      EMAGE's motion beats: per joint the speed |x_{t+1} - x_{t-1}| / 2 divided
//                    by the joint's mean speed over the reference motion, its local minima of
//                    order kJointBeatOrder (strictly below the kJointBeatOrder frames each
//                    side) where it is above kJointBeatFloor: the stops that end strokes.
//   onset beat consistency  per audio onset (waveform onsets, the first and last
//                    kOnsetMargin seconds left out) the mean over joints of
//                    exp(-d^2 / (2 sigma^2)), d to that joint's nearest motion beat; averaged
//                    over onsets.
//   pairwise L1      mean |p^i_t - p^j_t| over pairs of motions for the same audio.
//   Frechet          ||mu_r - mu_g||^2 + tr(S_r + S_g - 2 (S_r^1/2 S_g S_r^1/2)^1/2) between
//                    Gaussians fitted to per-window kinematic features (frechet_features); the
//                    realism number gesture papers report as FGD, here without a learned
//                    encoder, so its values are not comparable with published FGDs.
//   jitter           mean norm of the joint acceleration (second differences x fps^2), m/s^2.
//   seam continuity  per frame, the change |p_t - p_{t-1}| and the acceleration
//                    |p_{t+1} - 2 p_t + p_{t-1}|, each a mean over channels; at each window seam
//                    s the largest of each over the joint, frames s-1 .. s+kSeamReach (all that
//                    Eq. 2 moves and the frame before), against the same largest values over
//                    every stretch of as many frames inside windows. A seam is visible when its
//                    joint goes beyond the 99th percentile of the stretches on either.
//   jaw-loudness     Pearson correlation of the jaw's rotation angle with the loudness (0
//                    when either series is constant).
#include <span>
#include <vector>

#include "metrics/kinematics.h"
#include "speaker/layout.h"

namespace vkg::metrics {

inline constexpr double kBeatSigma = 0.3;       // seconds
inline constexpr double kBeatTolerance = 0.1;   // seconds, for beat hits
inline constexpr double kBeatThreshold = 0.05;  // m/s
inline constexpr int kBeatReach = 10;           // frames each side of a candidate beat
inline constexpr int kFrechetWindow = 8;        // frames
inline constexpr int kFrechetStride = 4;

struct PartL1 {
  double face = 0, body = 0, hands = 0;
  double pose = 0;  // body and hands together: mean over all their channels
};
// `ref` and `gen` are [frames, layout.size()].
PartL1 part_l1(const speaker::ParameterLayout& layout, std::span<const float> ref,
               std::span<const float> gen);

double joint_error_mm(const JointTrack& ref, const JointTrack& gen);
double velocity_error_mm_s(const JointTrack& ref, const JointTrack& gen);
double jitter(const JointTrack& track);

std::vector<double> motion_beats(const JointTrack& track, double threshold = kBeatThreshold);
// Sum (not mean) of the per-beat terms, so clips can be pooled: divide by the beat count.
double beat_consistency_sum(std::span<const double> audio_beats,
                            std::span<const double> motion_beats, double sigma = kBeatSigma);
int beat_hits(std::span<const double> audio_beats, std::span<const double> motion_beats,
              double tolerance = kBeatTolerance);

inline constexpr int kJointBeatOrder = 7;  // frames
// EMAGE's evaluation code keeps minima above 0.1 of the joint's mean speed (docs/references.md says
// 0.3; the released emage_evaltools BC class sets 0.10).
inline constexpr double kJointBeatFloor = 0.1;  // of the joint's mean speed
inline constexpr double kOnsetMargin = 2.0;     // seconds left out at each end

// The joints EMAGE's beat consistency reads: spine to head, collars and arms (SMPL-X 3, 6, 9,
// 12, 13, 14, 15, 16, 17, 18, 19, 20, 21).
const std::vector<int>& beat_joints();
// Per joint of `track`, its speed |x_{t+1} - x_{t-1}| / 2 (metres per frame) summed over
// frames 1 .. frames-2, and the number of those frames: pool clips, then divide.
struct SpeedSums {
  std::vector<double> sums;
  long long frames = 0;
  void add(const SpeedSums& other);
  std::vector<double> means() const;
};
SpeedSums joint_speed_sums(const JointTrack& track);
// Motion beats per joint (seconds), speeds normalised by `mean_speed` (one per joint).
std::vector<std::vector<double>> joint_beats(const JointTrack& track,
                                             std::span<const double> mean_speed);
// The onsets between kOnsetMargin and duration - kOnsetMargin seconds.
std::vector<double> inner_onsets(std::span<const double> onsets, double duration);
// Sum over `onsets` of the per-onset mean over joints (pool clips, divide by the onset count).
double onset_beat_consistency_sum(std::span<const double> onsets,
                                  const std::vector<std::vector<double>>& beats,
                                  double sigma = kBeatSigma);
double l1_div(const JointTrack& track);

// `params` is [frames, channels].
double l1_variance(std::span<const float> params, int channels);
double pairwise_l1(const std::vector<std::span<const float>>& motions);

// Per window of kFrechetWindow frames every kFrechetStride: the mean position of each joint
// and the mean absolute velocity of each coordinate: [windows, 6 x joints].
std::vector<double> frechet_features(const JointTrack& track);
// `a` and `b` are [n, dims] sample rows (n >= 1 each).
double frechet_distance(std::span<const double> a, std::span<const double> b, int dims);

inline constexpr int kSeamReach = 10;  // k of seed Eq. 2

// The raw values behind seam continuity, so clips can be pooled before the percentiles.
struct SeamSamples {
  std::vector<double> seam_change, seam_acceleration;        // per seam, over its joint
  std::vector<double> stretch_change, stretch_acceleration;  // per stretch inside windows
  void append(const SeamSamples& other);
};
// `seams` are frames s (1 <= s < frames) where a new window's output begins; `params` is
// [frames, channels]. Seams whose joint runs past either end of the clip are left out.
SeamSamples seam_samples(std::span<const float> params, int channels, std::span<const int> seams,
                         int reach = kSeamReach);

struct SeamContinuity {
  int seams = 0, stretches = 0;
  double seam_change = 0, seam_acceleration = 0;      // means over seams
  double within_change = 0, within_acceleration = 0;  // means over stretches
  double change_p99 = 0, acceleration_p99 = 0;        // 99th percentiles of the stretches
  int visible = 0;                                    // seams beyond either percentile
};
SeamContinuity seam_continuity(const SeamSamples& samples);
// The seams of recurrent inference (docs/design.md "Inference"): windows of `window` frames
// every `stride`, the last aligned to the end; the output switches to a window at its first
// frame (the frame it shares with the previous one), as gesture::Generator assembles it.
std::vector<int> inference_seams(int frames, int window = speaker::kWindow,
                                 int stride = speaker::kWindow - 1);

double pearson(std::span<const double> a, std::span<const double> b);
// The jaw's rotation angle per frame of a motion's `poses` [frames, 165].
std::vector<double> jaw_opening(std::span<const double> poses);

}  // namespace vkg::metrics
