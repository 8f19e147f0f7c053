// The push constants of col2im.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_COL2IM_PUSH_H
#define VKG_SHADERS_COL2IM_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(Col2imPush)
  uint H, O, OH;  // input height, output channels and height (z and y of the grid are n, oy)
  uint pad_top;
  uint offset_b, offset_y;  // elements (cols starts at 0)
VKG_PUSH_END(Col2imPush)

#endif
