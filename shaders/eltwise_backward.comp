#version 450
#extension GL_GOOGLE_include_directive : require
// dx = dy * (x > 0 ? 1 : slope), written or added to dx (ACCUMULATE) so that gradients
// from several consumers sum without a separate pass.
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) readonly buffer In { float x[]; };
layout(binding = 1) readonly buffer Grad { float dy[]; };
layout(binding = 2) buffer GradIn { float dx[]; };
#include "eltwise_backward_push.h"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float d = dy[p.offset_dy + i];
    float g = x[p.offset_x + i] > 0.0 ? d : p.slope * d;
    uint at = p.offset_dx + i;
    dx[at] = ACCUMULATE ? dx[at] + g : g;
  }
}
