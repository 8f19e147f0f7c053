// The push constants of adam.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_ADAM_PUSH_H
#define VKG_SHADERS_ADAM_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(AdamPush)
  uint count;
  uint offset_param, offset_grad, offset_m, offset_v;    // in the written bindings (grad: its view)
  uint offset_param_in, offset_m_in, offset_v_in;        // in the texel views read from
  float beta1, one_minus_beta1, beta2, one_minus_beta2;  // 1 - beta formed in double
  float eps, weight_decay;
VKG_PUSH_END(AdamPush)

#endif
