// The push constants of loss.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_LOSS_PUSH_H
#define VKG_SHADERS_LOSS_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(LossPush)
  uint count;  // elements visited: numel(pred), or rows for FIRST_FRAME_L1
  uint time;   // last-axis length (VELOCITY_L1, FIRST_FRAME_L1)
  uint terms;  // the mean's denominator
  uint offset_pred, offset_target, offset_value, offset_grad;
  float scale, weight, constant;
  uint chunk;  // elements per workgroup
VKG_PUSH_END(LossPush)

#endif
