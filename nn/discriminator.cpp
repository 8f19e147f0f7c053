#include "nn/discriminator.h"

#include <string>

namespace vkg::nn {
namespace {

Conv1dParams params(uint32_t stride) {
  Conv1dParams p;
  p.stride = stride;
  p.pad_left = p.pad_right = 1;
  return p;
}

}  // namespace

std::vector<PatchDiscriminator::Block> PatchDiscriminator::make_blocks(ParameterStore& store,
                                                                       uint32_t channels) {
  std::vector<Block> blocks;
  uint32_t in = 2 * channels;
  const char* names[] = {"c1", "c2", "c3"};
  int index = 0;
  for (uint32_t out : {64u, 128u, 256u}) {
    std::string name = names[index++];
    blocks.push_back({Conv1d(store, name + ".conv", in, out, 4, params(2)),
                      BatchNorm(store, name + ".bn", out)});
    in = out;
  }
  return blocks;
}

PatchDiscriminator::PatchDiscriminator(ParameterStore& store, uint32_t channels)
    : blocks_(make_blocks(store, channels)), out_(store, "out", 256, 1, 4, params(1)) {}

Value PatchDiscriminator::operator()(Graph& g, const Value& p) const {
  Value h = concat(g, {p, velocity(g, p)});
  for (const Block& b : blocks_) h = b.bn(g, leaky_relu(g, b.conv(g, h)));
  return out_(g, h);
}

}  // namespace vkg::nn
