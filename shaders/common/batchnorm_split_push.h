// The push constants of the split BatchNorm kernels (batchnorm_stats.comp,
// batchnorm_finalize.comp, batchnorm_apply.comp, batchnorm_backward_sums.comp,
// batchnorm_backward_apply.comp), shared by the shaders and nn/ops/batchnorm.cpp. Each kernel
// reads the members it needs; offsets count from each binding's start.
#ifndef VKG_SHADERS_BATCHNORM_SPLIT_PUSH_H
#define VKG_SHADERS_BATCHNORM_SPLIT_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(BatchNormSplitPush)
  uint batch, channels, spatial;
  uint spatial_multiplier, spatial_shifts;  // fast division by spatial (fastdiv.glsl)
  uint splits, chunk;  // stretches of the N*S values of a channel, values per stretch
  uint offset_x, offset_y, offset_dy, offset_dx;
  uint offset_gamma, offset_beta, offset_mean, offset_var, offset_saved;
  uint offset_dgamma, offset_dbeta;
  float eps, momentum;
VKG_PUSH_END(BatchNormSplitPush)

#endif
