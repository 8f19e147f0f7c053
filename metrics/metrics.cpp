#include "metrics/metrics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vkg::metrics {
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

double mean_of(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / double(v.size());
}

// The q-quantile with linear interpolation between order statistics (numpy's default).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double at = q * double(v.size() - 1);
  const size_t below = size_t(std::floor(at));
  const size_t above = std::min(v.size() - 1, below + 1);
  return v[below] + (at - double(below)) * (v[above] - v[below]);
}

}  // namespace

PartL1 part_l1(const speaker::ParameterLayout& layout, std::span<const float> ref,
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
          range(size_t(layout.left_hand()), D), range(size_t(layout.body()), D)};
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

const std::vector<int>& beat_joints() {
  static const std::vector<int> joints = {3, 6, 9, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21};
  return joints;
}

void SpeedSums::add(const SpeedSums& other) {
  if (sums.empty()) sums.assign(other.sums.size(), 0.0);
  if (other.sums.size() != sums.size())
    throw std::invalid_argument("SpeedSums: tracks of different joints");
  for (size_t j = 0; j < sums.size(); ++j) sums[j] += other.sums[j];
  frames += other.frames;
}

std::vector<double> SpeedSums::means() const {
  std::vector<double> m(sums.size(), 0.0);
  if (frames > 0)
    for (size_t j = 0; j < sums.size(); ++j) m[j] = sums[j] / double(frames);
  return m;
}

SpeedSums joint_speed_sums(const JointTrack& track) {
  SpeedSums s;
  s.sums.assign(size_t(track.count()), 0.0);
  for (int t = 1; t + 1 < track.frames; ++t)
    for (int j = 0; j < track.count(); ++j)
      s.sums[size_t(j)] += distance(track.at(t + 1, j), track.at(t - 1, j)) / 2;
  s.frames = std::max(0, track.frames - 2);
  return s;
}

std::vector<std::vector<double>> joint_beats(const JointTrack& track,
                                             std::span<const double> mean_speed) {
  if (mean_speed.size() != size_t(track.count()))
    throw std::invalid_argument("joint_beats: one mean speed per joint");
  const int T = track.frames;
  std::vector<std::vector<double>> beats(size_t(track.count()));
  std::vector<double> speed(size_t(std::max(T, 0)), 0.0);
  for (int j = 0; j < track.count(); ++j) {
    if (!(mean_speed[size_t(j)] > 0) || T < 3) continue;
    // Speeds exist for frames 1 .. T-2; the ends repeat their neighbours, so they are never
    // strictly below them.
    for (int t = 1; t + 1 < T; ++t)
      speed[size_t(t)] =
          distance(track.at(t + 1, j), track.at(t - 1, j)) / 2 / mean_speed[size_t(j)];
    speed[0] = speed[1];
    speed[size_t(T - 1)] = speed[size_t(T - 2)];
    for (int t = 1; t + 1 < T; ++t) {
      const double v = speed[size_t(t)];
      if (!(v > kJointBeatFloor)) continue;
      bool minimum = true;
      for (int k = 1; k <= kJointBeatOrder && minimum; ++k)
        minimum =
            v < speed[size_t(std::max(0, t - k))] && v < speed[size_t(std::min(T - 1, t + k))];
      if (minimum) beats[size_t(j)].push_back(double(t) / track.fps);
    }
  }
  return beats;
}

std::vector<double> inner_onsets(std::span<const double> onsets, double duration) {
  std::vector<double> inner;
  for (double a : onsets)
    if (a >= kOnsetMargin && a <= duration - kOnsetMargin) inner.push_back(a);
  return inner;
}

double onset_beat_consistency_sum(std::span<const double> onsets,
                                  const std::vector<std::vector<double>>& beats, double sigma) {
  if (beats.empty()) return 0;
  double sum = 0;
  for (double a : onsets) {
    double per_joint = 0;
    for (const std::vector<double>& joint : beats) {
      double nearest = std::numeric_limits<double>::infinity();
      for (double m : joint) nearest = std::min(nearest, std::abs(a - m));
      if (std::isfinite(nearest)) per_joint += std::exp(-nearest * nearest / (2 * sigma * sigma));
    }
    sum += per_joint / double(beats.size());
  }
  return sum;
}

double l1_div(const JointTrack& track) {
  if (track.frames == 0 || track.count() == 0) return 0;
  const size_t values = size_t(track.count()) * 3;
  std::vector<double> mean(values, 0.0);
  for (int t = 0; t < track.frames; ++t)
    for (size_t k = 0; k < values; ++k) mean[k] += track.at(t, 0)[k];
  for (double& m : mean) m /= double(track.frames);
  double sum = 0;
  for (int t = 0; t < track.frames; ++t)
    for (size_t k = 0; k < values; ++k) sum += std::abs(track.at(t, 0)[k] - mean[k]);
  return sum / double(track.frames);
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

void SeamSamples::append(const SeamSamples& other) {
  auto add = [](std::vector<double>& to, const std::vector<double>& from) {
    to.insert(to.end(), from.begin(), from.end());
  };
  add(seam_change, other.seam_change);
  add(seam_acceleration, other.seam_acceleration);
  add(stretch_change, other.stretch_change);
  add(stretch_acceleration, other.stretch_acceleration);
}

SeamSamples seam_samples(std::span<const float> params, int channels, std::span<const int> seams,
                         int reach) {
  const size_t C = size_t(channels);
  if (C == 0 || params.size() % C != 0 || reach < 0)
    throw std::invalid_argument("seam_samples: not whole frames");
  const int T = int(params.size() / C);
  auto value = [&](int t, size_t k) { return double(params[size_t(t) * C + k]); };
  // change[t]: into frame t from t - 1; acceleration[t]: centred on t.
  std::vector<double> change(size_t(std::max(T, 1)), 0.0), acceleration(change.size(), 0.0);
  for (int t = 1; t < T; ++t) {
    for (size_t k = 0; k < C; ++k) change[t] += std::abs(value(t, k) - value(t - 1, k));
    change[t] /= double(C);
  }
  for (int t = 1; t + 1 < T; ++t) {
    for (size_t k = 0; k < C; ++k)
      acceleration[t] += std::abs(value(t + 1, k) - 2 * value(t, k) + value(t - 1, k));
    acceleration[t] /= double(C);
  }
  // A stretch of frames [first, last] (the joint's length): its largest change between two of
  // its frames and its largest acceleration centred on one of them.
  auto largest = [&](int first, int last, double& c, double& a) {
    c = a = 0;
    for (int t = first + 1; t <= last; ++t) c = std::max(c, change[t]);
    for (int t = first; t <= last; ++t) a = std::max(a, acceleration[t]);
  };
  const int length = reach + 2;  // frames s-1 .. s+reach
  std::vector<bool> near_seam(size_t(std::max(T, 1)), false);
  SeamSamples out;
  for (int s : seams) {
    if (s < 1 || s >= T) continue;
    // The joint and the frames whose acceleration reaches into it.
    for (int t = std::max(0, s - 2); t <= std::min(T - 1, s + reach + 1); ++t) near_seam[t] = true;
    if (s - 2 < 0 || s + reach + 1 > T - 1) continue;
    double c = 0, a = 0;
    largest(s - 1, s + reach, c, a);
    out.seam_change.push_back(c);
    out.seam_acceleration.push_back(a);
  }
  // Every stretch whose frames and their neighbours lie inside one window.
  for (int first = 1; first + length < T; ++first) {
    const int last = first + length - 1;
    bool clear = true;
    for (int t = first - 1; t <= last + 1 && clear; ++t) clear = !near_seam[t];
    if (!clear) continue;
    double c = 0, a = 0;
    largest(first, last, c, a);
    out.stretch_change.push_back(c);
    out.stretch_acceleration.push_back(a);
  }
  return out;
}

SeamContinuity seam_continuity(const SeamSamples& samples) {
  SeamContinuity c;
  c.seams = int(samples.seam_change.size());
  c.stretches = int(samples.stretch_change.size());
  c.seam_change = mean_of(samples.seam_change);
  c.seam_acceleration = mean_of(samples.seam_acceleration);
  c.within_change = mean_of(samples.stretch_change);
  c.within_acceleration = mean_of(samples.stretch_acceleration);
  c.change_p99 = quantile(samples.stretch_change, 0.99);
  c.acceleration_p99 = quantile(samples.stretch_acceleration, 0.99);
  if (c.stretches > 0)
    for (int k = 0; k < c.seams; ++k)
      c.visible += samples.seam_change[size_t(k)] > c.change_p99 ||
                   samples.seam_acceleration[size_t(k)] > c.acceleration_p99;
  return c;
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

}  // namespace vkg::metrics
