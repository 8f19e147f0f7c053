#include "gesture/discriminator.h"

#include <string>

namespace vkg::gesture {
namespace {

nn::Conv1dParams params(uint32_t stride) {
  nn::Conv1dParams p;
  p.stride = stride;
  p.pad_left = p.pad_right = 1;
  return p;
}

}  // namespace

std::vector<PatchDiscriminator::Block> PatchDiscriminator::make_blocks(nn::ParameterStore& store,
                                                                       uint32_t channels) {
  std::vector<Block> blocks;
  uint32_t in = 2 * channels;
  const char* names[] = {"c1", "c2", "c3"};
  int index = 0;
  for (uint32_t out : {64u, 128u, 256u}) {
    std::string name = names[index++];
    blocks.push_back({nn::Conv1d(store, name + ".conv", in, out, 4, params(2)),
                      nn::BatchNorm(store, name + ".bn", out)});
    in = out;
  }
  return blocks;
}

PatchDiscriminator::PatchDiscriminator(nn::ParameterStore& store, uint32_t channels)
    : blocks_(make_blocks(store, channels)), out_(store, "out", 256, 1, 4, params(1)) {}

nn::Value PatchDiscriminator::operator()(nn::Graph& g, const nn::Value& p) const {
  nn::Value h = nn::concat(g, {p, nn::velocity(g, p)});
  for (const Block& b : blocks_) h = b.bn(g, nn::leaky_relu(g, b.conv(g, h)));
  return out_(g, h);
}

}  // namespace vkg::gesture
