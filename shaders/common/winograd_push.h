// The push constants of winograd.comp, shared by the shader and nn/ops/winograd.cpp.
#ifndef VKG_SHADERS_WINOGRAD_PUSH_H
#define VKG_SHADERS_WINOGRAD_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(WinogradPush)
  uint batch, in_channels, out_channels, frames;  // the convolution's N, C_in, C_out, T
  uint tiles;                                     // tiles of four outputs per row: T / 4
  uint count;  // the stage's items: weights (o, c); the others groups of four tiles
  uint mul_columns, shifts_columns;          // fast division by the items per row (fastdiv.glsl)
  uint mul_batch, shifts_batch;              // and by N
  uint offset_src, offset_bias, offset_dst;  // elements
VKG_PUSH_END(WinogradPush)

#endif
