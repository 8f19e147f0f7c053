// Elementwise kernels read and write four values per access where they can: on a CPU driver
// an access costs about the same for a vec4 as for a float, so a vec4 view of the same
// binding moves four times the data per access.
#ifndef QUADS_GLSL
#define QUADS_GLSL

#include "texel_reads.glsl"

// How many leading quads of `count` values the vec4 views take: all of them when every
// tensor starts on a multiple of four values (`offsets` is the OR of the element offsets),
// none otherwise. The float views take the rest, from element 4 * quads_of(...).
uint quads_of(uint count, uint offsets) {
  return (offsets & 3u) == 0u ? count / 4u : 0u;
}

#endif
