#include "fitting/smooth_motion.h"

#include <Eigen/Geometry>
#include <cmath>

#include "body/savitzky_golay.h"

namespace vkg::fitting {
namespace {

constexpr int kJoints = body::kFullPose / 3;

Eigen::Quaterniond quaternion(const double* axis_angle) {
  const Eigen::Vector3d v(axis_angle[0], axis_angle[1], axis_angle[2]);
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

void write_axis_angle(const Eigen::Quaterniond& q, double* out) {
  // The shorter way round (w >= 0): angle in [0, pi].
  const Eigen::Quaterniond r = q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
  const Eigen::AngleAxisd a(r);
  const Eigen::Vector3d v = a.axis() * a.angle();
  for (int k = 0; k < 3; ++k) out[k] = v[k];
}

// Each channel of a [frames, channels] double array through the filter.
std::vector<double> filtered(const body::SavitzkyGolay& filter, const std::vector<double>& in,
                             int frames, int channels) {
  const std::vector<float> single(in.begin(), in.end());
  const std::vector<float> out = filter(single, uint32_t(frames), uint32_t(channels));
  std::vector<double> result(in);
  // The filter runs in float; only the change it makes is rounded, not the value itself.
  for (size_t i = 0; i < in.size(); ++i) result[i] = in[i] + (double(out[i]) - double(single[i]));
  return result;
}

}  // namespace

body::Motion smooth_motion(const body::Motion& motion, const MotionSmoothing& smoothing) {
  if (smoothing.window == 0 || motion.frames < smoothing.window) return motion;
  const body::SavitzkyGolay filter(smoothing.window, smoothing.order);
  const int T = motion.frames;
  body::Motion out = motion;

  std::vector<double> q(size_t(T) * kJoints * 4);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < kJoints; ++j) {
      Eigen::Quaterniond r = quaternion(&motion.poses[(size_t(t) * kJoints + j) * 3]);
      double* slot = &q[(size_t(t) * kJoints + j) * 4];
      if (t > 0) {
        const double* before = slot - kJoints * 4;
        const double dot =
            before[0] * r.w() + before[1] * r.x() + before[2] * r.y() + before[3] * r.z();
        if (dot < 0) r.coeffs() = -r.coeffs();
      }
      slot[0] = r.w(), slot[1] = r.x(), slot[2] = r.y(), slot[3] = r.z();
    }
  const std::vector<double> q_smooth = filtered(filter, q, T, kJoints * 4);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < kJoints; ++j) {
      const double* s = &q_smooth[(size_t(t) * kJoints + j) * 4];
      const Eigen::Quaterniond r = Eigen::Quaterniond(s[0], s[1], s[2], s[3]).normalized();
      write_axis_angle(r, &out.poses[(size_t(t) * kJoints + j) * 3]);
    }
  out.translation = filtered(filter, motion.translation, T, 3);
  if (motion.expression_count() > 0)
    out.expressions = filtered(filter, motion.expressions, T, motion.expression_count());
  return out;
}

}  // namespace vkg::fitting
