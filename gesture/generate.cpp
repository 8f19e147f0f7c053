#include "gesture/generate.h"

#include <algorithm>
#include <stdexcept>

namespace vkg::gesture {

std::vector<uint32_t> generation_windows(uint32_t frames, uint32_t window, uint32_t stride) {
  if (stride == 0 || stride > window)
    throw std::invalid_argument("generation stride must be in [1, window]");
  std::vector<uint32_t> starts{0};
  if (frames <= window) return starts;
  while (starts.back() + window < frames) starts.push_back(starts.back() + stride);
  starts.back() = frames - window;  // the last window ends with the speech
  if (starts.size() > 1 && starts[starts.size() - 2] == starts.back()) starts.pop_back();
  return starts;
}

// The audio encoder for a batch of windows, recorded once.
struct Generator::Encoder {
  Recording rec;
  nn::Graph graph;
  nn::Value features, audio;
  Encoder(Device& device, const Audio2Gestures& net, uint32_t batch, bool batch_statistics)
      : rec(device), graph(rec, batch_statistics ? nn::Pass::BatchStatistics : nn::Pass::Eval) {
    const auto& c = net.config();
    features = graph.input({batch, c.frames, c.features});
    audio = net.encode_audio(graph, features);
  }
};

// The pose encoder and decoders for one window, recorded once and replayed per window.
struct Generator::Decoder {
  Recording rec;
  nn::Graph graph;
  nn::Value audio, pose, out;
  Decoder(Device& device, const Audio2Gestures& net) : rec(device), graph(rec, nn::Pass::Eval) {
    const auto& c = net.config();
    pose = graph.input({1, c.pose()});
    // One window in an eval graph: the decoders' input and output are laid out in place
    // (ChannelJoin); each window's audio is uploaded straight into the input's first part, and
    // the three decoders write into the output, which is downloaded whole.
    nn::ChannelJoin input = net.decoder_input(graph, 1);
    if (!input.part(0)) throw std::logic_error("generator: the decoders' input is not in place");
    audio = *input.part(0);
    nn::ChannelJoin output = net.output_layout(graph, 1);
    Audio2Gestures::Output o = net.decode(graph, input, audio, pose, &output);
    out = output.join(graph, {o.face, o.body, o.hands});
  }
};

Generator::Generator(Device& device, const Audio2Gestures& net, const nn::ParameterStore& store,
                     const GenerateOptions& options)
    : device_(device), net_(net), options_(options) {
  if (!store.allocated()) throw std::logic_error("generator: parameters not allocated");
  if (options.encoder_batch == 0) throw std::invalid_argument("encoder_batch must be positive");
}

Generator::~Generator() = default;

Generator::Encoder& Generator::encoder(uint32_t batch, bool batch_statistics) {
  auto& slot = encoders_[{batch, batch_statistics}];
  if (!slot) slot = std::make_unique<Encoder>(device_, net_, batch, batch_statistics);
  return *slot;
}

Generated Generator::run(std::span<const float> features, uint32_t frames,
                         std::span<const float> initial_pose) {
  return stream(features, frames, initial_pose).take();
}

GenerationStream Generator::stream(std::span<const float> features, uint32_t frames,
                                   std::span<const float> initial_pose) {
  return GenerationStream(*this, features, frames, initial_pose);
}

GenerationStream::GenerationStream(Generator& generator, std::span<const float> features,
                                   uint32_t frames, std::span<const float> initial_pose)
    : generator_(generator), options_(generator.options_) {
  const Audio2GesturesConfig& c = generator.net_.config();
  if (frames == 0) throw std::invalid_argument("generation needs at least one frame");
  if (features.size() != size_t(frames) * c.features)
    throw std::invalid_argument("generation: features do not hold frames x features values");
  if (initial_pose.size() != c.pose())
    throw std::invalid_argument("generation: the initial pose needs " + std::to_string(c.pose()) +
                                " values");
  features_.assign(features.begin(), features.end());
  starts_ = generation_windows(frames, c.frames, options_.stride);
  pose_.assign(initial_pose.begin(), initial_pose.end());
  frame_major_.resize(size_t(c.frames) * c.outputs());
  result_.frames = frames;
  result_.channels = c.outputs();
  result_.window_starts = starts_;
  result_.values.assign(size_t(frames) * c.outputs(), 0.0f);
  assembled_ = result_.values;
  if (!generator.decoder_)
    generator.decoder_ = std::make_unique<Generator::Decoder>(generator.device_, generator.net_);
}

void GenerationStream::publish() {
  const uint32_t frames = result_.frames, channels = result_.channels;
  const bool filtered = options_.filter && frames >= uint32_t(filter_.window());
  uint32_t final = frames;
  if (!done()) {
    const uint32_t assembled = starts_[decoded_], reach = filtered ? uint32_t(filter_.half()) : 0;
    final = assembled > reach ? assembled - reach : 0;
  }
  for (uint32_t t = published_; t < final; ++t) {
    const std::span<float> out =
        std::span<float>(result_.values).subspan(size_t(t) * channels, channels);
    if (filtered)
      filter_.filter_frame(assembled_, frames, channels, t, out);
    else
      std::copy_n(assembled_.begin() + size_t(t) * channels, channels, out.begin());
  }
  published_ = std::max(published_, final);
}

// The audio path of the windows from `first` on: the remaining windows go in as few submits
// as the encoder batch allows, of sizes that differ by one at most (9 and 8 of 17 windows, not
// 16 and 1), so each submit's batch statistics cover a like share of the speech.
void GenerationStream::encode_batch(size_t first) {
  const Audio2GesturesConfig& c = generator_.net_.config();
  const uint32_t window = c.frames, frames = result_.frames;
  const size_t remaining = starts_.size() - first;
  const size_t submits = (remaining + options_.encoder_batch - 1) / options_.encoder_batch;
  const uint32_t batch = uint32_t((remaining + submits - 1) / submits);
  Generator::Encoder& e = generator_.encoder(batch, options_.batch_statistics && frames >= window);
  std::vector<float> input(size_t(batch) * window * c.features);
  for (uint32_t b = 0; b < batch; ++b)
    for (uint32_t t = 0; t < window; ++t) {
      uint32_t source = std::min(starts_[first + b] + t, frames - 1);
      std::copy_n(features_.begin() + size_t(source) * c.features, c.features,
                  input.begin() + (size_t(b) * window + t) * c.features);
    }
  e.graph.upload(e.features.tensor, input);
  e.rec.submit();
  audio_ = e.graph.download(e.audio.tensor);
  batch_first_ = first;
  encoded_ = first + batch;
}

// Decode, smooth onto the previous window, hand on the pose.
bool GenerationStream::next() {
  if (done()) return false;
  const Audio2GesturesConfig& c = generator_.net_.config();
  const uint32_t window = c.frames, outputs = c.outputs(), face = c.face();
  const size_t audio_floats = size_t(c.width) * window;
  const size_t k = decoded_;
  if (k == encoded_) encode_batch(k);
  Generator::Decoder& d = *generator_.decoder_;
  d.graph.upload(d.audio.tensor, std::span<const float>(audio_).subspan(
                                     (k - batch_first_) * audio_floats, audio_floats));
  d.graph.upload(d.pose.tensor, pose_);
  d.rec.submit();
  std::vector<float> out = d.graph.download(d.out.tensor);  // outputs x window
  for (uint32_t ch = 0; ch < outputs; ++ch)
    for (uint32_t t = 0; t < window; ++t)
      frame_major_[size_t(t) * outputs + ch] = out[size_t(ch) * window + t];
  if (k > 0 && options_.smooth) {
    // Eq. 2: one epsilon per window, from its first frame as the network made it, spread
    // over the first k frames.
    std::vector<float> epsilon(outputs);
    for (uint32_t ch = 0; ch < outputs; ++ch) epsilon[ch] = shared_[ch] - frame_major_[ch];
    for (uint32_t t = 0; t < std::min(options_.smooth_frames, window); ++t) {
      const float weight = 1.0f - float(t) / float(options_.smooth_frames);
      for (uint32_t ch = 0; ch < outputs; ++ch)
        frame_major_[size_t(t) * outputs + ch] += weight * epsilon[ch];
    }
  }
  // Later windows replace earlier ones from their first frame on.
  uint32_t keep = std::min(window, result_.frames - starts_[k]);
  std::copy_n(frame_major_.begin(), size_t(keep) * outputs,
              assembled_.begin() + size_t(starts_[k]) * outputs);
  if (k + 1 < starts_.size()) {
    uint32_t at = starts_[k + 1] - starts_[k];
    shared_.assign(frame_major_.begin() + size_t(at) * outputs,
                   frame_major_.begin() + size_t(at + 1) * outputs);
    pose_.assign(shared_.begin() + face, shared_.end());  // P = body ‖ hands
  }
  ++decoded_;
  publish();
  return true;
}

Generated GenerationStream::take() {
  while (next()) {
  }
  return std::move(result_);
}

}  // namespace vkg::gesture
