// The push constants of reduce_partials.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_REDUCE_PARTIALS_PUSH_H
#define VKG_SHADERS_REDUCE_PARTIALS_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(ReducePartialsPush)
  uint count, splits, offset_out;
VKG_PUSH_END(ReducePartialsPush)

#endif
