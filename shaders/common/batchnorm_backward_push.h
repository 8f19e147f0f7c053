// The push constants of batchnorm_backward.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_BATCHNORM_BACKWARD_PUSH_H
#define VKG_SHADERS_BATCHNORM_BACKWARD_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(BatchNormBackwardPush)
  uint batch, channels, spatial;
  uint spatial_multiplier, spatial_shifts;  // fast division by spatial (fastdiv.glsl)
  uint offset_x, offset_dy, offset_gamma, offset_saved, offset_dx, offset_dgamma, offset_dbeta;
VKG_PUSH_END(BatchNormBackwardPush)

#endif
