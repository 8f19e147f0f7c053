// The push constants of eltwise_backward.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_ELTWISE_BACKWARD_PUSH_H
#define VKG_SHADERS_ELTWISE_BACKWARD_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(EltwiseBackwardPush)
  uint count;
  float slope;
  uint offset_x, offset_dy, offset_dx;  // elements
VKG_PUSH_END(EltwiseBackwardPush)

#endif
