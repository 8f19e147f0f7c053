// The push constants of conv.comp, shared by the shader and the op that records it.
#ifndef VKG_SHADERS_CONV_PUSH_H
#define VKG_SHADERS_CONV_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(ConvPush)
  uint N, C, H, W;  // input
  uint O, OH, OW;   // output
  uint stride_h, stride_w;
  int pad_top, pad_left;
  uint offset_x, offset_w, offset_b, offset_y;              // elements
  uint offset_gamma, offset_beta, offset_mean, offset_var;  // the epilogue's BatchNorm
  float eps;
VKG_PUSH_END(ConvPush)

#endif
