#include "gesture/training_batch.h"

#include <algorithm>
#include <functional>
#include <random>

namespace vkg::gesture {
namespace {

// A stream of its own for every (seed, step): splitmix64 of the pair.
std::mt19937_64 step_rng(uint64_t seed, int64_t step) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ull * uint64_t(step + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return std::mt19937_64(z ^ (z >> 31));
}

// Draws window starts: the dataset's training windows, or any start of a training clip.
std::function<speaker::WindowStart()> window_drawer(const speaker::Dataset& data, bool any_start,
                                                    std::mt19937_64& rng) {
  if (!any_start) {
    const auto& starts = data.training_windows();
    return [&starts, &rng,
            pick = std::uniform_int_distribution<size_t>(0, starts.size() - 1)]() mutable {
      return starts[pick(rng)];
    };
  }
  // first[k]: how many starts the training clips before clips()[k] have.
  std::vector<size_t> first;
  std::vector<int> clip;
  size_t total = 0;
  for (size_t k = 0; k < data.clips().size(); ++k) {
    const speaker::Clip& c = data.clips()[k];
    if (c.validation || c.frames < speaker::kWindow) continue;
    first.push_back(total);
    clip.push_back(int(k));
    total += size_t(c.frames - speaker::kWindow + 1);
  }
  return [first = std::move(first), clip = std::move(clip), &rng,
          pick = std::uniform_int_distribution<size_t>(0, total - 1)]() mutable {
    const size_t u = pick(rng);
    const size_t k = size_t(std::upper_bound(first.begin(), first.end(), u) - first.begin()) - 1;
    return speaker::WindowStart{clip[k], int(u - first[k])};
  };
}

}  // namespace

void draw_training_batch(const speaker::Dataset& data, const Audio2GesturesConfig& config,
                         uint32_t windows, const BatchNoise& noise, uint64_t seed, int64_t step,
                         TrainingBatch& batch) {
  const uint32_t n = windows, frames = config.frames, face = config.face();
  const uint32_t outputs = config.outputs(), pose = config.pose();
  std::mt19937_64 rng = step_rng(seed, step);
  const std::function<speaker::WindowStart()> draw = window_drawer(data, noise.any_start, rng);
  std::vector<speaker::WindowStart> x(n), y(n);
  for (uint32_t i = 0; i < n; ++i) {
    x[i] = draw();
    y[i] = draw();
  }
  batch.features.resize(size_t(n) * frames * config.features);
  batch.params_x.resize(size_t(n) * outputs * frames);
  batch.params_y.resize(batch.params_x.size());
  std::vector<float> unused(batch.features.size());
  data.fill_batch(x, batch.features, batch.params_x);
  data.fill_batch(y, unused, batch.params_y);

  std::normal_distribution<double> standard(0.0, 1.0);
  batch.target_x = batch.params_x;
  batch.real_y = batch.params_y;
  batch.pose_x.resize(size_t(n) * pose);
  batch.pose_y.resize(size_t(n) * pose);
  const uint32_t ramp = std::min(noise.noise_frames, frames);
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t c = 0; c < pose; ++c) {
      const size_t row = (size_t(i) * outputs + face + c) * frames;
      const double xi_x = noise.sigma * standard(rng);
      const double xi_y = noise.sigma * standard(rng);
      batch.pose_x[size_t(i) * pose + c] = float(batch.params_x[row] + xi_x);
      batch.pose_y[size_t(i) * pose + c] = float(batch.params_y[row] + xi_y);
      for (uint32_t t = 0; t < ramp; ++t) {
        const double weight = 1.0 - double(t) / noise.noise_frames;
        batch.target_x[row + t] = float(batch.params_x[row + t] + weight * xi_x);
        batch.real_y[row + t] = float(batch.params_y[row + t] + weight * xi_y);
      }
    }
}

}  // namespace vkg::gesture
