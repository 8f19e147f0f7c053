// The push constants of fill.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_FILL_PUSH_H
#define VKG_SHADERS_FILL_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(FillPush)
  uint offset;
  uint count;
  float value;
VKG_PUSH_END(FillPush)

#endif
