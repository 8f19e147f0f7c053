#version 450
#extension GL_GOOGLE_include_directive : require
// y = leaky_relu(x) = x > 0 ? x : slope * x (slope 0 gives ReLU).
layout(local_size_x = 256) in;
layout(binding = 0) readonly buffer In { float x[]; };
layout(binding = 1) writeonly buffer Out { float y[]; };
#include "eltwise_push.h"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float v = x[p.offset_x + i];
    y[p.offset_y + i] = v > 0.0 ? v : p.slope * v;
  }
}
