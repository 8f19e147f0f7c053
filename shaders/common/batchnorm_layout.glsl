// Element m (of the N*S values) of channel c of an N x C x S tensor, from the tensor's start.
#ifndef BATCHNORM_LAYOUT_GLSL
#define BATCHNORM_LAYOUT_GLSL

#include "fastdiv.glsl"

uint channel_element(uint c, uint m) {
  uint n = fast_div(m, p.spatial_multiplier, p.spatial_shifts);
  return (n * p.channels + c) * p.spatial + (m - n * p.spatial);
}

#endif
