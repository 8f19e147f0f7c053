// The push constants of velocity.comp and velocity_backward.comp, shared by the shaders and the op
// that records them.
#ifndef VKG_SHADERS_VELOCITY_PUSH_H
#define VKG_SHADERS_VELOCITY_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(VelocityPush)
  uint rows, time;
  uint offset_src, offset_dst;
VKG_PUSH_END(VelocityPush)

#endif
