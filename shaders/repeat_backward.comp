#version 450
#extension GL_GOOGLE_include_directive : require
// Backward of repeat over time: dx[r] = sum over t of dy[r, t], one invocation per row
// summing in time order (deterministic). dx is written, or added when ACCUMULATE.
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) uniform samplerBuffer DY;
layout(binding = 1) buffer DX { float dx[]; };
#include "repeat_push.h"
#include "texel_reads.glsl"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint r = gl_GlobalInvocationID.x; r < p.rows; r += stride) {
    float s = 0.0;
    uint base = p.offset_src + r * p.time;
    for (uint t = 0; t < p.time; ++t) s += read_float(DY, base + t);
    uint o = p.offset_dst + r;
    dx[o] = ACCUMULATE ? dx[o] + s : s;
  }
}
