#include "speaker/metrics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vkg::speaker {
namespace {

void require_same(const JointTrack& a, const JointTrack& b, const char* what) {
  if (a.frames != b.frames || a.joints != b.joints)
    throw std::invalid_argument(std::string(what) + ": joint tracks of different shape");
}

double distance(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Per-frame mean joint speed (m/s) from central differences, so that a stop is found at its
// frame rather than half a frame late (one-sided at the ends).
std::vector<double> mean_speed(const JointTrack& track) {
  const int T = track.frames;
  std::vector<double> speed(size_t(T), 0.0);
  if (T < 2) return speed;
  for (int t = 0; t < T; ++t) {
    const int a = std::max(0, t - 1), b = std::min(T - 1, t + 1);
    double sum = 0;
    for (int j = 0; j < track.count(); ++j) sum += distance(track.at(b, j), track.at(a, j));
    speed[t] = sum / track.count() * track.fps / double(b - a);
  }
  return speed;
}

// Symmetric positive semi-definite square root.
Eigen::MatrixXd psd_sqrt(const Eigen::MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(m);
  Eigen::VectorXd root = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return solver.eigenvectors() * root.asDiagonal() * solver.eigenvectors().transpose();
}

}  // namespace

PartL1 part_l1(const ParameterLayout& layout, std::span<const float> ref,
               std::span<const float> gen) {
  const size_t D = size_t(layout.size());
  if (ref.size() != gen.size() || ref.size() % D != 0 || ref.empty())
    throw std::invalid_argument("part_l1: parameter arrays of different or empty shape");
  const size_t T = ref.size() / D;
  auto range = [&](size_t begin, size_t end) {
    double sum = 0;
    for (size_t t = 0; t < T; ++t)
      for (size_t k = begin; k < end; ++k) sum += std::abs(double(ref[t * D + k]) - gen[t * D + k]);
    return sum / double(T * (end - begin));
  };
  return {range(size_t(layout.face()), size_t(layout.body())),
          range(size_t(layout.body()), size_t(layout.left_hand())),
          range(size_t(layout.left_hand()), D)};
}

double joint_error_mm(const JointTrack& ref, const JointTrack& gen) {
  require_same(ref, gen, "joint_error_mm");
  double sum = 0;
  for (int t = 0; t < ref.frames; ++t)
    for (int j = 0; j < ref.count(); ++j) sum += distance(ref.at(t, j), gen.at(t, j));
  return 1000 * sum / (double(ref.frames) * ref.count());
}

double velocity_error_mm_s(const JointTrack& ref, const JointTrack& gen) {
  require_same(ref, gen, "velocity_error_mm_s");
  if (ref.frames < 2) return 0;
  double sum = 0;
  for (int t = 1; t < ref.frames; ++t)
    for (int j = 0; j < ref.count(); ++j) {
      double d[3];
      for (int c = 0; c < 3; ++c)
        d[c] = (ref.at(t, j)[c] - ref.at(t - 1, j)[c]) - (gen.at(t, j)[c] - gen.at(t - 1, j)[c]);
      sum += std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
  return 1000 * sum * ref.fps / (double(ref.frames - 1) * ref.count());
}

double jitter(const JointTrack& track) {
  if (track.frames < 3) return 0;
  double sum = 0;
  for (int t = 1; t + 1 < track.frames; ++t)
    for (int j = 0; j < track.count(); ++j) {
      double a2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double a = track.at(t + 1, j)[c] - 2 * track.at(t, j)[c] + track.at(t - 1, j)[c];
        a2 += a * a;
      }
      sum += std::sqrt(a2);
    }
  return sum * track.fps * track.fps / (double(track.frames - 2) * track.count());
}

std::vector<double> motion_beats(const JointTrack& track, double threshold) {
  const std::vector<double> speed = mean_speed(track);
  std::vector<double> beats;
  const int T = track.frames;
  for (int t = 1; t + 1 < T; ++t) {
    if (!(speed[t] < speed[t - 1] && speed[t] <= speed[t + 1])) continue;
    double before = 0, after = 0;
    for (int k = std::max(0, t - kBeatReach); k < t; ++k) before = std::max(before, speed[k]);
    for (int k = t + 1; k <= std::min(T - 1, t + kBeatReach); ++k)
      after = std::max(after, speed[k]);
    if (before - speed[t] >= threshold && after - speed[t] >= threshold)
      beats.push_back(double(t) / track.fps);
  }
  return beats;
}

double beat_consistency_sum(std::span<const double> audio_beats,
                            std::span<const double> motion_beats, double sigma) {
  double sum = 0;
  for (double a : audio_beats) {
    double nearest = std::numeric_limits<double>::infinity();
    for (double m : motion_beats) nearest = std::min(nearest, std::abs(a - m));
    if (std::isfinite(nearest)) sum += std::exp(-nearest * nearest / (2 * sigma * sigma));
  }
  return sum;
}

int beat_hits(std::span<const double> audio_beats, std::span<const double> motion_beats,
              double tolerance) {
  int hits = 0;
  for (double a : audio_beats)
    for (double m : motion_beats)
      if (std::abs(a - m) <= tolerance + 1e-9) {
        ++hits;
        break;
      }
  return hits;
}

double l1_variance(std::span<const float> params, int channels) {
  const size_t C = size_t(channels);
  if (C == 0 || params.empty() || params.size() % C != 0)
    throw std::invalid_argument("l1_variance: not whole frames");
  const size_t T = params.size() / C;
  std::vector<double> mean(C, 0.0);
  // Sum first, divide once: a constant channel's mean is then exactly its value.
  for (size_t i = 0; i < params.size(); ++i) mean[i % C] += params[i];
  for (double& m : mean) m /= double(T);
  double sum = 0;
  for (size_t i = 0; i < params.size(); ++i) sum += std::abs(params[i] - mean[i % C]);
  return sum / double(params.size());
}

double pairwise_l1(const std::vector<std::span<const float>>& motions) {
  if (motions.size() < 2) throw std::invalid_argument("pairwise_l1: needs two motions or more");
  double sum = 0;
  int pairs = 0;
  for (size_t i = 0; i < motions.size(); ++i)
    for (size_t j = i + 1; j < motions.size(); ++j) {
      if (motions[i].size() != motions[j].size() || motions[i].empty())
        throw std::invalid_argument("pairwise_l1: motions of different length");
      double d = 0;
      for (size_t k = 0; k < motions[i].size(); ++k)
        d += std::abs(double(motions[i][k]) - motions[j][k]);
      sum += d / double(motions[i].size());
      ++pairs;
    }
  return sum / pairs;
}

std::vector<double> frechet_features(const JointTrack& track) {
  std::vector<double> rows;
  const int J = track.count();
  for (int s = 0; s + kFrechetWindow <= track.frames; s += kFrechetStride) {
    std::vector<double> position(size_t(3 * J), 0.0), velocity(size_t(3 * J), 0.0);
    for (int t = s; t < s + kFrechetWindow; ++t)
      for (int j = 0; j < J; ++j)
        for (int c = 0; c < 3; ++c) {
          position[3 * j + c] += track.at(t, j)[c] / kFrechetWindow;
          if (t > s)
            velocity[3 * j + c] += std::abs(track.at(t, j)[c] - track.at(t - 1, j)[c]) * track.fps /
                                   (kFrechetWindow - 1);
        }
    rows.insert(rows.end(), position.begin(), position.end());
    rows.insert(rows.end(), velocity.begin(), velocity.end());
  }
  return rows;
}

double frechet_distance(std::span<const double> a, std::span<const double> b, int dims) {
  const size_t D = size_t(dims);
  if (D == 0 || a.empty() || b.empty() || a.size() % D != 0 || b.size() % D != 0)
    throw std::invalid_argument("frechet_distance: needs at least one sample row of each set");
  auto gaussian = [D](std::span<const double> rows, Eigen::VectorXd& mean, Eigen::MatrixXd& cov) {
    const Eigen::Index n = Eigen::Index(rows.size() / D);
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> x(
        rows.data(), n, Eigen::Index(D));
    mean = x.colwise().mean().transpose();
    const Eigen::MatrixXd centred = x.rowwise() - mean.transpose();
    cov = centred.transpose() * centred / double(n);
  };
  Eigen::VectorXd ma, mb;
  Eigen::MatrixXd sa, sb;
  gaussian(a, ma, sa);
  gaussian(b, mb, sb);
  const Eigen::MatrixXd ra = psd_sqrt(sa);
  const Eigen::MatrixXd middle = ra * sb * ra;
  const double cross = psd_sqrt(0.5 * (middle + middle.transpose())).trace();
  const double d = (ma - mb).squaredNorm() + sa.trace() + sb.trace() - 2 * cross;
  return std::max(0.0, d);
}

BoundaryJump boundary_jump(std::span<const float> params, int channels,
                           std::span<const int> seams) {
  const size_t C = size_t(channels);
  if (C == 0 || params.size() % C != 0) throw std::invalid_argument("boundary_jump: not frames");
  const int T = int(params.size() / C);
  std::vector<bool> is_seam(size_t(std::max(T, 1)), false);
  for (int s : seams)
    if (s >= 1 && s < T) is_seam[s] = true;
  double seam_sum = 0, within_sum = 0;
  int seam_count = 0, within_count = 0;
  for (int t = 1; t < T; ++t) {
    double d = 0;
    for (size_t k = 0; k < C; ++k)
      d += std::abs(double(params[t * C + k]) - params[(t - 1) * C + k]);
    d /= double(C);
    if (is_seam[t]) {
      seam_sum += d;
      ++seam_count;
    } else {
      within_sum += d;
      ++within_count;
    }
  }
  return {seam_count ? seam_sum / seam_count : 0.0, within_count ? within_sum / within_count : 0.0,
          seam_count};
}

std::vector<int> inference_seams(int frames, int window, int stride) {
  if (frames <= window) return {};
  std::vector<int> starts{0};
  while (starts.back() + window < frames) starts.push_back(starts.back() + stride);
  starts.back() = frames - window;
  if (starts[starts.size() - 2] == starts.back()) starts.pop_back();
  return std::vector<int>(starts.begin() + 1, starts.end());
}

double pearson(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size() || a.size() < 2)
    throw std::invalid_argument("pearson: two series of the same length >= 2");
  // A constant series correlates with nothing (rounding in its mean would say otherwise).
  auto constant = [](std::span<const double> x) {
    return std::all_of(x.begin(), x.end(), [&](double v) { return v == x[0]; });
  };
  if (constant(a) || constant(b)) return 0;
  const double n = double(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa <= 0 || sbb <= 0) return 0;
  return sab / std::sqrt(saa * sbb);
}

std::vector<double> jaw_opening(std::span<const double> poses) {
  std::vector<double> angle;
  for (size_t t = 0; t + 165 <= poses.size(); t += 165) {
    const double* j = poses.data() + t + 66;
    angle.push_back(std::sqrt(j[0] * j[0] + j[1] * j[1] + j[2] * j[2]));
  }
  return angle;
}

}  // namespace vkg::speaker
