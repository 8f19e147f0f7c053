#version 450
#extension GL_GOOGLE_include_directive : require
// Frame-to-frame velocity along time of rows (N x C) x T: v[r, t] = x[r, t] - x[r, t - 1]
// for t >= 1 and v[r, 0] = 0, so the velocity keeps the sequence's length (the
// discriminator reads parameters and velocities side by side).
layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) writeonly buffer V { float v[]; };
#include "velocity_push.h"
#include "texel_reads.glsl"

void main() {
  uint count = p.rows * p.time;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < count; i += stride) {
    uint t = i % p.time;
    v[p.offset_dst + i] =
        t == 0 ? 0.0 : read_float(X, p.offset_src + i) - read_float(X, p.offset_src + i - 1);
  }
}
