#version 450
#extension GL_GOOGLE_include_directive : require
// y = leaky_relu(x) = x > 0 ? x : slope * x (slope 0 gives ReLU), four values per access
// where the offsets allow (quads.glsl).
layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer X4;
layout(binding = 1) writeonly buffer Out { float y[]; };
layout(binding = 1) writeonly buffer Out4 { vec4 y4[]; };
#include "eltwise_push.h"
#include "quads.glsl"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  uint quads = quads_of(p.count, p.offset_x | p.offset_y);
  for (uint q = gl_GlobalInvocationID.x; q < quads; q += stride) {
    vec4 v = texelFetch(X4, int(p.offset_x / 4 + q));
    y4[p.offset_y / 4 + q] = mix(p.slope * v, v, greaterThan(v, vec4(0.0)));
  }
  for (uint i = quads * 4 + gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float v = read_quad_float(X4, p.offset_x + i);
    y[p.offset_y + i] = v > 0.0 ? v : p.slope * v;
  }
}
