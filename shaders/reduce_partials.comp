#version 450
#extension GL_GOOGLE_include_directive : require
// The fixed-order final step of a split reduction: out[i] += sum over s < splits of
// partial[s * count + i] (out[i] = that sum without ADD), s ascending, so the result is the
// same bits on every run (no float atomics). The split kernels wrote the partial sums into
// a scratch buffer.
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ADD = true;
layout(binding = 0) uniform samplerBuffer Partials;
layout(binding = 1) buffer Out { float result[]; };
#include "reduce_partials_push.h"
#include "texel_reads.glsl"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float sum = 0.0;
    for (uint s = 0; s < p.splits; ++s) sum += read_float(Partials, s * p.count + i);
    result[p.offset_out + i] = ADD ? result[p.offset_out + i] + sum : sum;
  }
}
