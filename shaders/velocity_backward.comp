#version 450
#extension GL_GOOGLE_include_directive : require
// Backward of velocity.comp: dx[r, t] = dv[r, t] (t >= 1) - dv[r, t + 1] (t + 1 < T); each
// element is one subtraction, so the order is fixed. dx is written, or added when
// ACCUMULATE.
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) uniform samplerBuffer DV;
layout(binding = 1) buffer DX { float dx[]; };
#include "velocity_push.h"
#include "texel_reads.glsl"

void main() {
  uint count = p.rows * p.time;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < count; i += stride) {
    uint t = i % p.time;
    float own = t >= 1 ? read_float(DV, p.offset_src + i) : 0.0;
    float next = t + 1 < p.time ? read_float(DV, p.offset_src + i + 1) : 0.0;
    float g = own - next;
    uint o = p.offset_dst + i;
    dx[o] = ACCUMULATE ? dx[o] + g : g;
  }
}
