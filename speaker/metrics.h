#pragma once
// The numbers co-speech gesture research judges generated motion by, as plain functions of
// parameter arrays (the network's vectors, normalised: layout.h), joint tracks
// (kinematics.h) and speech events given as times, so each can be tested on hand-made cases.
// Definitions:
//   part L1          mean |ref - gen| over frames and a part's channels (face / body =
//                    latent + jaw [+ translation] / hands), in normalised units.
//   joint error      mean Euclidean distance of corresponding joints, millimetres.
//   velocity error   mean Euclidean distance of joint velocities (first differences x fps), mm/s.
//   motion beats     local minima of the mean joint speed (central differences) whose neighbourhood
//   (kBeatReach
//                    frames each side) rises at least `threshold` m/s above them on both
//                    sides: the stops that end strokes, not the stillness of rest.
//   beat consistency (1/|A|) sum over audio beats a of exp(-min_m (a - m)^2 / (2 sigma^2)),
//                    sigma = kBeatSigma = 0.3 s as REFERENCES.md gives it (0 with no motion
//                    beat, undefined with no audio beat).
//   beat hits        the fraction of audio beats with a motion beat within +-100 ms.
//   L1 variance      mean |p_t - mean_t p| over frames and channels: zero for a still motion.
//   pairwise L1      mean |p^i_t - p^j_t| over pairs of motions for the same audio.
//   Frechet          ||mu_r - mu_g||^2 + tr(S_r + S_g - 2 (S_r^1/2 S_g S_r^1/2)^1/2) between
//                    Gaussians fitted to per-window kinematic features (frechet_features); the
//                    realism number gesture papers report as FGD, here without a learned
//                    encoder, so its values are not comparable with published FGDs.
//   jitter           mean norm of the joint acceleration (second differences x fps^2), m/s^2.
//   boundary jump    mean |p_t - p_{t-1}| over channels at window seams against all other
//                    frames (within windows); a ratio near 1 means seams are invisible.
//   jaw-loudness     Pearson correlation of the jaw's rotation angle with the loudness (0
//                    when either series is constant).
#include <span>
#include <vector>

#include "speaker/kinematics.h"
#include "speaker/layout.h"

namespace vkg::speaker {

inline constexpr double kBeatSigma = 0.3;       // seconds
inline constexpr double kBeatTolerance = 0.1;   // seconds, for beat hits
inline constexpr double kBeatThreshold = 0.05;  // m/s
inline constexpr int kBeatReach = 10;           // frames each side of a candidate beat
inline constexpr int kFrechetWindow = 8;        // frames
inline constexpr int kFrechetStride = 4;

struct PartL1 {
  double face = 0, body = 0, hands = 0;
};
// `ref` and `gen` are [frames, layout.size()].
PartL1 part_l1(const ParameterLayout& layout, std::span<const float> ref,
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

// `params` is [frames, channels].
double l1_variance(std::span<const float> params, int channels);
double pairwise_l1(const std::vector<std::span<const float>>& motions);

// Per window of kFrechetWindow frames every kFrechetStride: the mean position of each joint
// and the mean absolute velocity of each coordinate: [windows, 6 x joints].
std::vector<double> frechet_features(const JointTrack& track);
// `a` and `b` are [n, dims] sample rows (n >= 1 each).
double frechet_distance(std::span<const double> a, std::span<const double> b, int dims);

struct BoundaryJump {
  double at_seams = 0, within = 0;
  int seams = 0;
};
// `seams` are frames s (1 <= s < frames) where a new window's output begins.
BoundaryJump boundary_jump(std::span<const float> params, int channels, std::span<const int> seams);
// The seams of recurrent inference (DESIGN.md "Inference"): windows of `window` frames
// every `stride`, the last aligned to the end; the output switches to a window at its first
// frame (the frame it shares with the previous one), as nn::Generator assembles it.
std::vector<int> inference_seams(int frames, int window = kWindow, int stride = kWindow - 1);

double pearson(std::span<const double> a, std::span<const double> b);
// The jaw's rotation angle per frame of a motion's `poses` [frames, 165].
std::vector<double> jaw_opening(std::span<const double> poses);

}  // namespace vkg::speaker
