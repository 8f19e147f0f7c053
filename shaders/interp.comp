#version 450
// Linear interpolation along the last axis: x of rows x n_in -> y of rows x n_out.
#extension GL_GOOGLE_include_directive : require
#include "linear_source.glsl"

layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer X;
layout(binding = 1) writeonly buffer Y { float y[]; };
#include "interp_push.h"
#include "texel_reads.glsl"

void main() {
  uint count = p.rows * p.n_out;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < count; i += stride) {
    uint row = i / p.n_out;
    uint t = i - row * p.n_out;
    uint i0, i1;
    float lambda;
    linear_source(t, p.n_in, p.n_out, i0, i1, lambda);
    uint base = p.offset_src + row * p.n_in;
    y[p.offset_dst + i] =
        (1.0 - lambda) * read_float(X, base + i0) + lambda * read_float(X, base + i1);
  }
}
