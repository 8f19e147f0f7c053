// The push constants of conv_weight_grad.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_CONV_WEIGHT_GRAD_PUSH_H
#define VKG_SHADERS_CONV_WEIGHT_GRAD_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(ConvWeightGradPush)
  uint N, C, H, W;  // input
  uint O, OH, OW;   // output
  uint stride_h, stride_w;
  int pad_top, pad_left;
  uint offset_x, offset_dy, offset_dw;  // elements
  uint mul_p, shifts_p;                 // fast division by OH * OW
  uint mul_ow, shifts_ow;               // fast division by OW
  uint k_chunk;                         // k per split (a multiple of KU), N * OH * OW unsplit
VKG_PUSH_END(ConvWeightGradPush)

#endif
