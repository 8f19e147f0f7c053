#include "gesture/audio2gestures.h"

#include <stdexcept>
#include <string>

namespace vkg::gesture {
namespace {

constexpr uint32_t kUNetLevels = 4;
constexpr float kSlope = 0.2f;  // every LeakyReLU of the table

// "pad time (a, b)" of the table: the time axis is H of the Conv2d's N x 1 x T x F input.
nn::Conv2dParams audio_conv(uint32_t stride, uint32_t pad_before, uint32_t pad_after) {
  nn::Conv2dParams p;
  p.stride_h = p.stride_w = stride;
  p.pad_top = pad_before;
  p.pad_bottom = pad_after;
  return p;
}

nn::Conv1dParams same_padding() {
  nn::Conv1dParams p;
  p.pad_left = p.pad_right = 1;
  return p;
}

nn::Conv1dParams halving() {
  nn::Conv1dParams p;
  p.stride = 2;
  p.pad_left = p.pad_right = 1;
  return p;
}

nn::ConvTranspose1dParams doubling() {
  nn::ConvTranspose1dParams p;
  p.stride = 2;
  p.padding = 1;
  return p;
}

}  // namespace

AudioConvBlock::AudioConvBlock(nn::ParameterStore& store, const std::string& name, uint32_t in,
                               uint32_t out, uint32_t kh, uint32_t kw,
                               const nn::Conv2dParams& params)
    : conv_(store, name + ".conv", in, out, kh, kw, params), bn_(store, name + ".bn", out) {}

nn::Value AudioConvBlock::operator()(nn::Graph& g, const nn::Value& x) const {
  return conv_(g, x, {kSlope, &bn_});
}

UNet1d::UNet1d(nn::ParameterStore& store, const std::string& name, uint32_t channels) {
  // Registered level by level in state_dict order: down.0 .. down.3, then up.0 .. up.3.
  std::vector<std::pair<nn::Conv1d, nn::BatchNorm>> downs;
  for (uint32_t i = 0; i < kUNetLevels; ++i) {
    std::string at = name + ".down." + std::to_string(i);
    downs.emplace_back(nn::Conv1d(store, at + ".conv", channels, channels, 4, halving()),
                       nn::BatchNorm(store, at + ".bn", channels));
  }
  for (uint32_t i = 0; i < kUNetLevels; ++i) {
    std::string at = name + ".up." + std::to_string(i);
    uint32_t in = i == 0 ? channels : 2 * channels;
    levels_.push_back({downs[i].first, downs[i].second,
                       nn::ConvTranspose1d(store, at + ".conv", in, channels, 4, doubling()),
                       nn::BatchNorm(store, at + ".bn", channels)});
  }
}

nn::Value UNet1d::operator()(nn::Graph& g, const nn::Value& x, const nn::Value* into) const {
  // up.0 reads the deepest level; up.i (i > 0) its predecessor next to down.(3 - i). The
  // concatenation that reads down.j is laid out before down.j is made (joins[j]), so that
  // down.j and the up level beside it can write into it.
  const size_t levels = levels_.size();
  std::vector<nn::Value> down;
  std::vector<nn::ChannelJoin> joins;
  joins.reserve(levels);  // the parts handed out stay where they are
  nn::Value h = x;
  for (size_t j = 0; j < levels; ++j) {
    const Level& level = levels_[j];
    const nn::Value* out = nullptr;
    if (j + 1 < levels) {
      std::vector<uint32_t> shape = level.down.output_shape(h);
      out = joins.emplace_back(g, std::vector{shape, shape}).part(1);
    }
    h = level.down(g, h, {kSlope, &level.down_bn}, out);
    down.push_back(h);
  }
  for (size_t i = 0; i < levels; ++i) {
    nn::Value in = i == 0 ? h : joins[levels - 1 - i].join(g, {h, down[levels - 1 - i]});
    const nn::Value* out = i + 1 < levels ? joins[levels - 2 - i].part(0) : into;
    h = levels_[i].up(g, in, {0.0f, &levels_[i].up_bn}, out);  // ReLU
  }
  return h;
}

Decoder::Decoder(nn::ParameterStore& store, const std::string& name, uint32_t in, uint32_t hidden,
                 uint32_t out)
    : c1_(store, name + ".c1", in, hidden, 3, same_padding()),
      c2_(store, name + ".c2", hidden, hidden, 3, same_padding()),
      c3_(store, name + ".c3", hidden, out, 3, same_padding()) {}

nn::Value Decoder::operator()(nn::Graph& g, const nn::Value& x, const nn::Value* into) const {
  return c3_(g, c2_(g, c1_(g, x, {kSlope}), {kSlope}), into);
}

Audio2Gestures::Audio2Gestures(nn::ParameterStore& store, const Audio2GesturesConfig& config)
    : config_(config),
      c1_(store, "audio.c1", 1, config.width / 8, 4, 4, audio_conv(2, 1, 1)),
      c2_(store, "audio.c2", config.width / 8, config.width / 2, 4, 4, audio_conv(2, 1, 1)),
      c3_(store, "audio.c3", config.width / 2, config.width, 4, 4, audio_conv(1, 1, 2)),
      c4_(store, "audio.c4", config.width, config.width, 3, 1, audio_conv(1, 1, 1)),
      unet_(store, "audio.unet", config.width),
      l1_(store, "pose.l1", config.pose(), config.width / 2),
      l2_(store, "pose.l2", config.width / 2, config.width / 2),
      l3_(store, "pose.l3", config.width / 2, config.pose_feature()),
      face_(store, "face", config.width + config.pose_feature(), config.width, config.face()),
      body_(store, "body", config.width + config.pose_feature(), config.width, config.body()),
      hand_(store, "hand", config.width + config.pose_feature(), config.width, config.hands()) {
  if (config.width < 8 || config.width % 8)
    throw std::invalid_argument("network width must be a positive multiple of 8, got " +
                                std::to_string(config.width));
}

Audio2Gestures::Output Audio2Gestures::operator()(nn::Graph& g, const nn::Value& features,
                                                  const nn::Value& initial_pose) const {
  return forward_traced(g, features, initial_pose, nullptr);
}

Audio2Gestures::Output Audio2Gestures::forward_traced(nn::Graph& g, const nn::Value& features,
                                                      const nn::Value& initial_pose,
                                                      Trace* trace) const {
  nn::ChannelJoin input = decoder_input(g, features.dim(0));
  return decode(g, input, encode_audio(g, features, trace, input.part(0)), initial_pose, trace,
                nullptr);
}

nn::Value Audio2Gestures::encode_audio(nn::Graph& g, const nn::Value& features, Trace* trace,
                                       const nn::Value* into) const {
  Trace local;
  Trace& t = trace ? *trace : local;
  uint32_t n = features.dim(0);
  t.c1 = c1_(g, g.view(features, {n, 1, config_.frames, config_.features}));
  t.c2 = c2_(g, t.c1);
  t.c3 = c3_(g, t.c2);
  t.c4 = c4_(g, t.c3);
  // C x H x W -> C x (H * W), row-major: time step h's W columns stay next to each other.
  t.reshaped = g.view(t.c4, {n, t.c4.dim(1), t.c4.dim(2) * t.c4.dim(3)});
  t.interpolated = nn::interpolate_linear(g, t.reshaped, config_.frames);
  t.unet = unet_(g, t.interpolated, into);
  return t.unet;
}

nn::ChannelJoin Audio2Gestures::decoder_input(nn::Graph& g, uint32_t batch) const {
  return nn::ChannelJoin(
      g, {{batch, config_.width, config_.frames}, {batch, config_.pose_feature(), config_.frames}});
}

nn::ChannelJoin Audio2Gestures::output_layout(nn::Graph& g, uint32_t batch) const {
  const uint32_t t = config_.frames;
  return nn::ChannelJoin(
      g, {{batch, config_.face(), t}, {batch, config_.body(), t}, {batch, config_.hands(), t}});
}

Audio2Gestures::Output Audio2Gestures::decode(nn::Graph& g, const nn::ChannelJoin& input,
                                              const nn::Value& audio, const nn::Value& initial_pose,
                                              Trace* trace, const nn::ChannelJoin* output) const {
  Trace local;
  Trace& t = trace ? *trace : local;
  t.pose = l3_(g, l2_(g, l1_(g, initial_pose, {kSlope}), {kSlope}));
  t.joined = input.join(g, {audio, nn::repeat_time(g, t.pose, config_.frames, input.part(1))});
  auto part = [output](size_t i) { return output ? output->part(i) : nullptr; };
  return {face_(g, t.joined, part(0)), body_(g, t.joined, part(1)), hand_(g, t.joined, part(2))};
}

}  // namespace vkg::gesture
