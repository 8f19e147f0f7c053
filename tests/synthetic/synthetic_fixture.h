#pragma once
// A synthetic speaker made once per test binary (espeak-ng needed), and the measures the
// tests judge it by: strokes of a joint, the fraction of onsets with a stroke, correlation.
// Header-only, so that the folder's one glob per suite builds it into the suite.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "audio/analysis.h"
#include "audio/decode.h"
#include "audio/prosody.h"
#include "audio/resample.h"
#include "body/lbs_joints.h"
#include "body/model.h"
#include "body/motion.h"
#include "synthetic/synthetic.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::synthetic::testing {

// A stroke: the hand stopping at the end of a fast movement, i.e. the first local minimum
// of a joint's speed after a local maximum of at least `min_peak` m/s that falls below a
// quarter of that maximum (a dip that does not nearly stop is no stroke).
inline bool have_espeak() {
  return std::system("command -v espeak-ng >/dev/null 2>&1") == 0;
}

inline const std::filesystem::path& test_speaker_dir() {
  static const std::filesystem::path dir = testing_support::scratch_dir() / "speaker_seed7";
  return dir;
}

inline const SpeakerSummary& test_speaker() {
  static const SpeakerSummary summary = [] {
    SpeakerOptions o;
    o.out = test_speaker_dir();
    o.minutes = 0.4;
    o.seed = 7;
    return make_speaker(o);
  }();
  return summary;
}

inline audio::Prosody clip_prosody(const std::filesystem::path& wav) {
  const audio::Audio a = audio::decode(wav);
  return audio::analyze_prosody(audio::resample(a.samples, a.sample_rate, audio::kSpeechRate));
}

inline std::vector<double> joint_track(const body::Model& model, const body::Motion& motion,
                                       int joint) {
  const body::JointSubset subset = body::joint_subset(model);
  std::vector<double> out;
  for (int t = 0; t < motion.frames; ++t) {
    const std::vector<double> j = body::posed_joints(model, subset, motion.frame(model, t));
    out.insert(out.end(), j.begin() + 3 * joint, j.begin() + 3 * joint + 3);
  }
  return out;
}

inline std::vector<double> strokes(const std::vector<double>& track, double fps,
                                   double min_peak = 0.5) {
  const int n = int(track.size() / 3);
  std::vector<double> speed(size_t(std::max(n, 0)), 0.0);
  for (int t = 1; t + 1 < n; ++t) {
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = track[size_t(3 * (t + 1) + c)] - track[size_t(3 * (t - 1) + c)];
      d2 += d * d;
    }
    speed[size_t(t)] = std::sqrt(d2) * fps / 2;
  }
  std::vector<double> out;
  double peak = 0;  // the highest speed since the last stroke
  for (int t = 1; t + 1 < n; ++t) {
    const double v = speed[size_t(t)];
    if (v >= speed[size_t(t - 1)] && v > speed[size_t(t + 1)]) peak = std::max(peak, v);
    if (peak >= min_peak && v <= speed[size_t(t - 1)] && v < speed[size_t(t + 1)] &&
        v < 0.25 * peak) {
      out.push_back(t / fps);
      peak = 0;
    }
  }
  return out;
}

inline double fraction_with_stroke(const std::vector<double>& onsets,
                                   const std::vector<double>& strokes, double window = 0.1) {
  if (onsets.empty()) return 0;
  int hit = 0;
  for (double a : onsets)
    hit += std::any_of(strokes.begin(), strokes.end(),
                       [&](double s) { return std::abs(s - a) <= window; });
  return double(hit) / double(onsets.size());
}

inline double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = std::min(a.size(), b.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= double(n), mb /= double(n);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

}  // namespace vkg::synthetic::testing
