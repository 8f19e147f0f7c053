// The push constants of interp.comp and interp_backward.comp, shared by the shaders and the op that
// records them.
#ifndef VKG_SHADERS_INTERP_PUSH_H
#define VKG_SHADERS_INTERP_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(InterpPush)
  uint rows, n_in, n_out;
  uint offset_src, offset_dst;
VKG_PUSH_END(InterpPush)

#endif
