#version 450
#extension GL_GOOGLE_include_directive : require
// Sets count floats from offset to one value (recorder fills only repeat a 32-bit word;
// this kernel also takes per-dispatch values through push constants).
layout(local_size_x = 256) in;
layout(binding = 0) writeonly buffer Out { float data[]; };
#include "fill_push.h"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) data[p.offset + i] = p.value;
}
