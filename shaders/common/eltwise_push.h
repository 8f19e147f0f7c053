// The push constants of eltwise.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_ELTWISE_PUSH_H
#define VKG_SHADERS_ELTWISE_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(EltwisePush)
  uint count;
  float slope;
  uint offset_x, offset_y;  // elements
VKG_PUSH_END(EltwisePush)

#endif
