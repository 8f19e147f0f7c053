// The push constants of rgba_to_yuv420.comp, shared by the shader and render/yuv420.cpp.
#ifndef VKG_SHADERS_YUV420_PUSH_H
#define VKG_SHADERS_YUV420_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(Yuv420Push)
  uint width, height;  // width a multiple of 8, height even
  // The 8x2 blocks converted: columns [8 first_block, 8 (first_block + blocks)), rows
  // [2 first_pair, 2 (first_pair + pairs)).
  uint first_block, blocks, first_pair, pairs;
  uint offset_src, offset_dst;
VKG_PUSH_END(Yuv420Push)

#endif
