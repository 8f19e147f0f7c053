// The push constants of conv_bias_grad.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_CONV_BIAS_GRAD_PUSH_H
#define VKG_SHADERS_CONV_BIAS_GRAD_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(ConvBiasGradPush)
  uint N, O, T;  // dy is N x O x T
  uint offset_dy, offset_db;
  uint chunk;  // terms per split
VKG_PUSH_END(ConvBiasGradPush)

#endif
