// The push constants of sgd.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_SGD_PUSH_H
#define VKG_SHADERS_SGD_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(SgdPush)
  uint count;
  uint offset_param, offset_grad, offset_buf;
  float momentum, weight_decay;
VKG_PUSH_END(SgdPush)

#endif
