#pragma once
// Per-channel normalisation to zero mean and unit variance over the training frames, for the
// network's parameters and for the 29 speech features (whose channels differ in scale by
// ~35x). A channel that does not vary on the training split (std below kConstantChannel, e.g.
// the expressions of a motion without any) keeps scale 1: it is only centred, so that noise
// in new data is not blown up.
#include <span>
#include <vector>

namespace vkg::speaker {

inline constexpr double kConstantChannel = 1e-6;

struct ChannelStats {
  std::vector<double> mean;
  std::vector<double> scale;  // the standard deviation, or 1 for a constant channel

  int channels() const { return int(mean.size()); }
  // Row-major [frames, channels] in and out.
  void normalize(std::span<const double> raw, std::span<float> out) const;
  void denormalize(std::span<const float> normalised, std::span<double> out) const;
};

// Accumulates the statistics over several row-major [frames, channels] arrays.
class ChannelStatsBuilder {
 public:
  explicit ChannelStatsBuilder(int channels);
  void add(std::span<const double> rows);
  ChannelStats finish() const;  // population statistics; needs at least one frame

 private:
  int channels_;
  long long frames_ = 0;
  std::vector<double> sum_, sum_squares_, shift_;
};

}  // namespace vkg::speaker
