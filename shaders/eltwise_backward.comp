#version 450
#extension GL_GOOGLE_include_directive : require
// dx = dy * (x > 0 ? 1 : slope), written or added to dx (ACCUMULATE) so that gradients
// from several consumers sum without a separate pass; four values per access where the
// offsets allow (quads.glsl).
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) uniform samplerBuffer X4;
layout(binding = 1) uniform samplerBuffer DY4;
layout(binding = 2) buffer GradIn { float dx[]; };
layout(binding = 2) buffer GradIn4 { vec4 dx4[]; };
#include "eltwise_backward_push.h"
#include "quads.glsl"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  uint quads = quads_of(p.count, p.offset_x | p.offset_dy | p.offset_dx);
  for (uint q = gl_GlobalInvocationID.x; q < quads; q += stride) {
    vec4 d = texelFetch(DY4, int(p.offset_dy / 4 + q));
    vec4 g = mix(p.slope * d, d, greaterThan(texelFetch(X4, int(p.offset_x / 4 + q)), vec4(0.0)));
    uint at = p.offset_dx / 4 + q;
    dx4[at] = ACCUMULATE ? dx4[at] + g : g;
  }
  for (uint i = quads * 4 + gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float d = read_quad_float(DY4, p.offset_dy + i);
    float g = read_quad_float(X4, p.offset_x + i) > 0.0 ? d : p.slope * d;
    uint at = p.offset_dx + i;
    dx[at] = ACCUMULATE ? dx[at] + g : g;
  }
}
