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

// Raises every scale in [begin, end) to at least `fraction` of the largest there. A channel
// that barely varies on the training split — a body PCA component beyond the motion's real
// degrees of freedom (a seated speaker's legs) — would otherwise turn the small differences of
// new data into normalised values in the hundreds, and dominate every L1 over its part.
void floor_scales(ChannelStats& stats, int begin, int end, double fraction);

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
