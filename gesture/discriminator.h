#pragma once
// The 1-D PatchGAN discriminator of the unpaired branch (docs/design.md "Training"): it reads a
// window of parameters beside their frame-to-frame velocity, [P ‖ velocity(P)], N x 2C x T,
// through Conv1d(k4, s2, p1) -> LeakyReLU -> BatchNorm blocks of 64, 128 and 256 channels
// and a final Conv1d(256, 1, 4, 1, p1): one realism score per patch of frames. Its tensors
// are named as the blocks here ("c1.conv.weight", "out.bias"); checkpoints put them under
// "disc.".
#include "nn/layers.h"

namespace vkg::gesture {

class PatchDiscriminator {
 public:
  // `channels`: the parameters per frame (69, or 72 with translation).
  PatchDiscriminator(nn::ParameterStore& store, uint32_t channels);
  // params N x channels x T -> scores N x 1 x T'.
  nn::Value operator()(nn::Graph& g, const nn::Value& params) const;

 private:
  struct Block {
    nn::Conv1d conv;
    nn::BatchNorm bn;
  };
  // The blocks register before the output layer: state_dict order.
  static std::vector<Block> make_blocks(nn::ParameterStore& store, uint32_t channels);

  std::vector<Block> blocks_;
  nn::Conv1d out_;
};

}  // namespace vkg::gesture
