#pragma once
// The audio2gestures generator of DR² as docs/design.md's network table lays it out, block by
// block, with the PyTorch state_dict names of that table. Input: speech features
// N x 128 x 29 (time x feature, read by the audio encoder's Conv2d as a 1-channel
// 128 x 29 image) and the initial pose N x 59; output: face N x 10 x 128, body
// N x 35 x 128 (38 with translation) and hands N x 24 x 128, all in normalised units.
#include <array>
#include <cstdint>

#include "nn/layers.h"

namespace vkg::gesture {

struct Audio2GesturesConfig {
  uint32_t frames = 128;
  uint32_t features = 29;
  bool translation = false;  // standing speakers: body 38 outputs, pose 62
  // The table's widths scale with this (c1 = w/8, c2 = w/2, c3, c4, U-Net and decoder
  // hidden layers = w, pose hidden = w/2, pose feature = w/8). 256 is the network; narrow
  // variants make the double-precision checks quick.
  uint32_t width = 256;

  uint32_t face() const { return 10; }
  uint32_t body() const { return translation ? 38 : 35; }
  uint32_t hands() const { return 24; }
  uint32_t pose() const { return body() + hands(); }
  uint32_t outputs() const { return face() + body() + hands(); }
  uint32_t pose_feature() const { return width / 8; }
};

// conv -> LeakyReLU(0.2) -> BatchNorm, the encoder's block ("audio.c1.conv", "audio.c1.bn").
class AudioConvBlock {
 public:
  AudioConvBlock(nn::ParameterStore& store, const std::string& name, uint32_t in, uint32_t out,
                 uint32_t kh, uint32_t kw, const nn::Conv2dParams& params);
  nn::Value operator()(nn::Graph& g, const nn::Value& x) const;

 private:
  nn::Conv2d conv_;
  nn::BatchNorm bn_;
};

// The 4-level 1-D U-Net on 256 channels: down Conv1d(4,2,1) -> LeakyReLU -> BN, up
// ConvTranspose1d(4,2,1) -> ReLU -> BN, each up after the first reading its predecessor
// concatenated with the matching down level.
class UNet1d {
 public:
  UNet1d(nn::ParameterStore& store, const std::string& name, uint32_t channels);
  // `into`, when given, is where the last level writes (a ChannelJoin's part).
  nn::Value operator()(nn::Graph& g, const nn::Value& x, const nn::Value* into = nullptr) const;

 private:
  struct Level {
    nn::Conv1d down;
    nn::BatchNorm down_bn;
    nn::ConvTranspose1d up;
    nn::BatchNorm up_bn;
  };
  std::vector<Level> levels_;
};

// Conv1d(288,256,3,1,1) -> LeakyReLU -> Conv1d(256,256,3,1,1) -> LeakyReLU ->
// Conv1d(256,out,3,1,1).
class Decoder {
 public:
  Decoder(nn::ParameterStore& store, const std::string& name, uint32_t in, uint32_t hidden,
          uint32_t out);
  // `into`, when given, is where the last layer writes (a ChannelJoin's part).
  nn::Value operator()(nn::Graph& g, const nn::Value& x, const nn::Value* into = nullptr) const;

 private:
  nn::Conv1d c1_, c2_, c3_;
};

class Audio2Gestures {
 public:
  Audio2Gestures(nn::ParameterStore& store, const Audio2GesturesConfig& config = {});

  struct Output {
    nn::Value face, body, hands;
  };
  // features N x frames x features, initial_pose N x pose().
  Output operator()(nn::Graph& g, const nn::Value& features, const nn::Value& initial_pose) const;

  // The two halves: the audio encoder (features -> N x width x frames), which does not see
  // the pose, and the pose encoder with the decoders. Generation runs the first for every
  // window at once and only the second recurrently.
  nn::Value encode_audio(nn::Graph& g, const nn::Value& features) const {
    return encode_audio(g, features, nullptr, nullptr);
  }
  Output decode(nn::Graph& g, const nn::Value& audio, const nn::Value& initial_pose) const {
    return decode(g, decoder_input(g, audio.dim(0)), audio, initial_pose, nullptr, nullptr);
  }
  // The decoders' input, audio (N x width x frames) next to the pose feature repeated over
  // time, laid out before either is made: a caller that writes the audio into input.part(0)
  // (an upload, when there is a part) saves decode() copying it.
  nn::ChannelJoin decoder_input(nn::Graph& g, uint32_t batch) const;
  // face ‖ body ‖ hands (N x outputs() x frames), laid out for decode() to write the three
  // decoders' outputs into, so that joining them copies nothing.
  nn::ChannelJoin output_layout(nn::Graph& g, uint32_t batch) const;
  Output decode(nn::Graph& g, const nn::ChannelJoin& input, const nn::Value& audio,
                const nn::Value& initial_pose, const nn::ChannelJoin* output = nullptr) const {
    return decode(g, input, audio, initial_pose, nullptr, output);
  }

  const Audio2GesturesConfig& config() const { return config_; }

  // The intermediate results, for checking each block against the network table.
  struct Trace {
    nn::Value c1, c2, c3, c4, reshaped, interpolated, unet, pose, joined;
  };
  Output forward_traced(nn::Graph& g, const nn::Value& features, const nn::Value& initial_pose,
                        Trace* trace) const;

 private:
  nn::Value encode_audio(nn::Graph& g, const nn::Value& features, Trace* trace,
                         const nn::Value* into) const;
  Output decode(nn::Graph& g, const nn::ChannelJoin& input, const nn::Value& audio,
                const nn::Value& initial_pose, Trace* trace, const nn::ChannelJoin* output) const;

  Audio2GesturesConfig config_;
  AudioConvBlock c1_, c2_, c3_, c4_;
  UNet1d unet_;
  nn::Linear l1_, l2_, l3_;
  Decoder face_, body_, hand_;
};

}  // namespace vkg::gesture
