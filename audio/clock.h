#pragma once
// Audio is the clock of the whole system. Generation, rendering and muxing all ask this one
// class how many video frames a clip has and which samples belong to each frame, so that
// they agree to the frame and to the sample.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace vkg::audio {

struct SampleRange {
  int64_t begin = 0;  // first sample of the frame
  int64_t end = 0;    // one past the last
  int64_t size() const { return end - begin; }
};

class Clock {
 public:
  // `sample_rate` is that of whatever is being counted: audio samples, or the frames of an
  // imported feature track (which need not be an integer rate).
  Clock(double fps, double sample_rate, int64_t num_samples)
      : fps_(fps), sample_rate_(sample_rate), num_samples_(num_samples) {
    if (!(std::isfinite(fps) && fps > 0))
      throw std::invalid_argument("frame rate must be positive, got " + std::to_string(fps));
    if (!(std::isfinite(sample_rate) && sample_rate > 0))
      throw std::invalid_argument("sample rate must be positive, got " +
                                  std::to_string(sample_rate));
    if (num_samples < 0) throw std::invalid_argument("negative sample count");
  }

  double fps() const { return fps_; }
  double sample_rate() const { return sample_rate_; }
  int64_t num_samples() const { return num_samples_; }
  double duration() const { return static_cast<double>(num_samples_) / sample_rate_; }

  // round(duration * fps), halves rounding up: a clip gets a frame once it covers half of it.
  int64_t frames() const { return std::llround(duration() * fps_); }

  // Frame t is shown at t / fps seconds; the features for frame t describe that instant.
  double time(int64_t frame) const { return static_cast<double>(frame) / fps_; }

  // Frame t owns the samples from its own instant to the next frame's. The ranges partition
  // the clip: the last frame also takes whatever the rounding of frames() left over.
  SampleRange samples(int64_t frame) const {
    int64_t count = frames();
    if (frame < 0 || frame >= count)
      throw std::out_of_range("frame " + std::to_string(frame) + " outside a clip of " +
                              std::to_string(count) + " frames");
    return {boundary(frame), frame + 1 == count ? num_samples_ : boundary(frame + 1)};
  }

 private:
  int64_t boundary(int64_t frame) const {
    int64_t at = std::llround(time(frame) * sample_rate_);
    return at < num_samples_ ? at : num_samples_;
  }

  double fps_;
  double sample_rate_;
  int64_t num_samples_;
};

}  // namespace vkg::audio
