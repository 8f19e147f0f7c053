#pragma once
// Recurrent generation (docs/design.md "Inference"): 128-frame windows every 127 frames (one
// frame of overlap), the last window aligned to the end of the speech; the first window
// starts from a given initial pose, each later one from the frame of the previous window
// at which it begins. The audio encoder does not see the pose, so it runs for every window
// in batches; only the pose encoder and the decoders run window after window. With
// smoothing (seed Eq. 2), window x's outputs are moved by max(0, 1 - t/k) * eps, with eps
// the previous window's value at the shared frame minus this window's first value and t
// counted from 0, so a window starts exactly where the previous one was. Smoothing applies
// to all outputs (face as well as pose). Clips shorter than a window are padded with their
// last feature frame and cut back. Then, as the authors' inference does, a Savitzky-Golay
// filter (window 11, degree 5: savitzky_golay.h) over the assembled frames takes out the
// frame-to-frame flicker the windows leave; clips shorter than its window are not filtered.
// Streaming: a window changes only frames from its own first one on, so once window k is
// decoded the frames before window k+1's start are assembled for good, and those more than
// the filter's half window before it are final (after the last window, all of them).
// GenerationStream decodes one window per next() and encodes the audio of a batch of windows only
// when the batch's first window is due, so the first frames do not wait for the whole speech's
// encoding.
// BatchNorm: the audio path's BatchNorms normalise by the speech's own statistics, over the
// windows of each encoder batch (their sizes differ by one at most, so a long speech does
// not end with a batch of one window), as in training, where they take each batch's:
// on speech it never heard, the running statistics leave the encoder's activations smaller
// than in training and the motion muted (docs/metrics.md "Gesture quality: what was measured").
// Speech shorter than a window, mostly the padding, and `batch_statistics = false` take the running
// statistics.
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "body/savitzky_golay.h"
#include "gesture/audio2gestures.h"

namespace vkg::gesture {

struct GenerateOptions {
  uint32_t stride = 127;
  bool smooth = true;
  uint32_t smooth_frames = 10;   // k of Eq. 2
  bool filter = true;            // the Savitzky-Golay post-filter
  bool batch_statistics = true;  // the audio path's BatchNorms on the speech's statistics
  uint32_t encoder_batch = 16;   // at most this many windows per audio-encoder submit
};

// First frames of the windows that cover `frames` frames.
std::vector<uint32_t> generation_windows(uint32_t frames, uint32_t window, uint32_t stride);

struct Generated {
  uint32_t frames = 0, channels = 0;
  std::vector<float> values;  // frames x channels (face ‖ body ‖ hands), normalised units
  std::vector<uint32_t> window_starts;
};

class Generator;

// One generation, window after window (from Generator::stream). It holds its own copy of the
// features and uses the generator's recordings: the generator must outlive it.
class GenerationStream {
 public:
  // Decodes the next window; false (and nothing done) once every window is decoded.
  bool next();
  bool done() const { return decoded_ == starts_.size(); }
  uint32_t windows() const { return uint32_t(starts_.size()); }
  uint32_t windows_decoded() const { return uint32_t(decoded_); }
  // Frames [0, final_frames()) of generated().values are final: later windows do not change
  // them.
  uint32_t final_frames() const { return published_; }
  // frames x channels; frames from final_frames() on are still zero.
  const Generated& generated() const { return result_; }
  // The finished generation (every window decoded first).
  Generated take();

 private:
  friend class Generator;
  GenerationStream(Generator& generator, std::span<const float> features, uint32_t frames,
                   std::span<const float> initial_pose);
  void encode_batch(size_t first);
  // Filters (or copies) the frames that have become final into result_.
  void publish();

  Generator& generator_;
  GenerateOptions options_;  // the generator's when the stream began
  std::vector<float> features_;
  std::vector<uint32_t> starts_;
  // The audio path of the windows [batch_first_, encoded_): one encoder batch at a time.
  std::vector<float> audio_;
  size_t batch_first_ = 0, encoded_ = 0;
  size_t decoded_ = 0;
  std::vector<float> pose_, shared_, frame_major_;
  std::vector<float> assembled_;  // frames x channels: the windows with Eq. 2, unfiltered
  body::SavitzkyGolay filter_;
  uint32_t published_ = 0;
  Generated result_;
};

class Generator {
 public:
  Generator(Device& device, const Audio2Gestures& net, const nn::ParameterStore& store,
            const GenerateOptions& options = {});
  ~Generator();
  Generator(const Generator&) = delete;
  Generator& operator=(const Generator&) = delete;

  // features: frames x features, normalised; initial_pose: pose(), normalised.
  Generated run(std::span<const float> features, uint32_t frames,
                std::span<const float> initial_pose);
  // The same generation window by window; run() is this stream run to its end.
  GenerationStream stream(std::span<const float> features, uint32_t frames,
                          std::span<const float> initial_pose);
  // Eq. 2, the post-filter or batch statistics on or off for later runs (each mode's
  // encoder is recorded once).
  void set_smoothing(bool on) { options_.smooth = on; }
  void set_filter(bool on) { options_.filter = on; }
  void set_batch_statistics(bool on) { options_.batch_statistics = on; }

 private:
  friend class GenerationStream;
  struct Encoder;
  struct Decoder;
  Encoder& encoder(uint32_t batch, bool batch_statistics);

  Device& device_;
  const Audio2Gestures& net_;
  GenerateOptions options_;
  std::map<std::pair<uint32_t, bool>, std::unique_ptr<Encoder>> encoders_;
  std::unique_ptr<Decoder> decoder_;
};

}  // namespace vkg::gesture
