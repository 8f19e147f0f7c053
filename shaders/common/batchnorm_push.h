// The push constants of batchnorm.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_BATCHNORM_PUSH_H
#define VKG_SHADERS_BATCHNORM_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(BatchNormPush)
  uint batch, channels, spatial;
  uint spatial_multiplier, spatial_shifts;  // fast division by spatial (fastdiv.glsl)
  uint offset_x, offset_y, offset_gamma, offset_beta, offset_mean, offset_var, offset_saved;
  float eps, momentum;
VKG_PUSH_END(BatchNormPush)

#endif
