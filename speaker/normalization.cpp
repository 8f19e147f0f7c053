#include "speaker/normalization.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vkg::speaker {

void ChannelStats::normalize(std::span<const double> raw, std::span<float> out) const {
  const size_t C = size_t(channels());
  if (C == 0 || raw.size() % C != 0 || out.size() != raw.size())
    throw std::invalid_argument("ChannelStats::normalize: " + std::to_string(raw.size()) +
                                " values for " + std::to_string(C) + " channels");
  for (size_t i = 0; i < raw.size(); ++i) out[i] = float((raw[i] - mean[i % C]) / scale[i % C]);
}

void ChannelStats::denormalize(std::span<const float> normalised, std::span<double> out) const {
  const size_t C = size_t(channels());
  if (C == 0 || normalised.size() % C != 0 || out.size() != normalised.size())
    throw std::invalid_argument("ChannelStats::denormalize: " + std::to_string(normalised.size()) +
                                " values for " + std::to_string(C) + " channels");
  for (size_t i = 0; i < normalised.size(); ++i)
    out[i] = double(normalised[i]) * scale[i % C] + mean[i % C];
}

ChannelStatsBuilder::ChannelStatsBuilder(int channels)
    : channels_(channels),
      sum_(size_t(channels), 0.0),
      sum_squares_(size_t(channels), 0.0),
      shift_(size_t(channels), 0.0) {}

void ChannelStatsBuilder::add(std::span<const double> rows) {
  const size_t C = size_t(channels_);
  if (rows.size() % C != 0)
    throw std::invalid_argument("ChannelStatsBuilder::add: not whole frames");
  // Sums are taken about the first frame seen, so that large offsets (a translation of
  // metres, log energies around -20) do not cancel the variance away.
  if (frames_ == 0 && !rows.empty())
    for (size_t c = 0; c < C; ++c) shift_[c] = rows[c];
  for (size_t i = 0; i < rows.size(); ++i) {
    const double d = rows[i] - shift_[i % C];
    sum_[i % C] += d;
    sum_squares_[i % C] += d * d;
  }
  frames_ += (long long)(rows.size() / C);
}

ChannelStats ChannelStatsBuilder::finish() const {
  if (frames_ == 0) throw std::invalid_argument("channel statistics need at least one frame");
  ChannelStats stats;
  const double n = double(frames_);
  for (int c = 0; c < channels_; ++c) {
    const double m = sum_[c] / n;
    const double variance = std::max(0.0, sum_squares_[c] / n - m * m);
    const double sd = std::sqrt(variance);
    stats.mean.push_back(shift_[c] + m);
    stats.scale.push_back(sd < kConstantChannel ? 1.0 : sd);
  }
  return stats;
}

void floor_scales(ChannelStats& stats, int begin, int end, double fraction) {
  if (begin < 0 || end > stats.channels() || begin > end)
    throw std::invalid_argument("floor_scales: channel range outside the statistics");
  double largest = 0;
  for (int c = begin; c < end; ++c) largest = std::max(largest, stats.scale[size_t(c)]);
  for (int c = begin; c < end; ++c)
    stats.scale[size_t(c)] = std::max(stats.scale[size_t(c)], fraction * largest);
}

}  // namespace vkg::speaker
