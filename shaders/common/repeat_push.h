// The push constants of repeat.comp and repeat_backward.comp, shared by the shaders and the op that
// records them.
#ifndef VKG_SHADERS_REPEAT_PUSH_H
#define VKG_SHADERS_REPEAT_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(RepeatPush)
  uint rows, time;
  uint offset_src, offset_dst;
VKG_PUSH_END(RepeatPush)

#endif
