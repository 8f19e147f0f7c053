// The push constants of concat.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_CONCAT_PUSH_H
#define VKG_SHADERS_CONCAT_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(ConcatPush)
  uint rows, row_length;
  uint src_offset, src_stride, dst_offset, dst_stride;
VKG_PUSH_END(ConcatPush)

#endif
