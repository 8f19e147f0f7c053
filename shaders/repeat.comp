#version 450
#extension GL_GOOGLE_include_directive : require
// Repeat over time: x of rows (N x C) -> y of rows x T, y[r, t] = x[r].
layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) writeonly buffer Y { float y[]; };
#include "repeat_push.h"
#include "texel_reads.glsl"

void main() {
  uint count = p.rows * p.time;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < count; i += stride)
    y[p.offset_dst + i] = read_float(X, p.offset_src + i / p.time);
}
