#version 450
// Backward of linear interpolation as a gather: each input sample j sums the output
// gradients of the samples t that read it (i0(t) == j with weight 1 - lambda, i1(t) == j
// with weight lambda). Those t have floor(s(t)) in {j - 1, j}, a contiguous range found in
// closed form, so no scatter and no atomics are needed. dx is written, or added when
// ACCUMULATE.
#extension GL_GOOGLE_include_directive : require
#include "linear_source.glsl"

layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) uniform samplerBuffer DY;
layout(binding = 1) buffer DX { float dx[]; };
#include "interp_push.h"
#include "texel_reads.glsl"

// ceil(a / b) for a >= 0 given as int (negative a gives 0).
uint ceil_div(int a, uint b) { return a <= 0 ? 0u : (uint(a) + b - 1) / b; }

void main() {
  uint count = p.rows * p.n_in;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < count; i += stride) {
    uint row = i / p.n_in;
    uint j = i - row * p.n_in;
    // s(t) >= j - 1  <=>  2t n_in >= (2j - 1) n_out - n_in (s is clamped at 0, so any t
    // qualifies for j <= 1);  s(t) < j + 1  <=>  2t n_in < (2j + 3) n_out - n_in.
    uint first = j <= 1 ? 0u : ceil_div(int((2 * j - 1) * p.n_out) - int(p.n_in), 2 * p.n_in);
    uint end = min(ceil_div(int((2 * j + 3) * p.n_out) - int(p.n_in), 2 * p.n_in), p.n_out);
    float g = 0.0;
    uint base = p.offset_src + row * p.n_out;
    for (uint t = first; t < end; ++t) {
      uint i0, i1;
      float lambda;
      linear_source(t, p.n_in, p.n_out, i0, i1, lambda);
      float d = read_float(DY, base + t);
      if (i0 == j) g += (1.0 - lambda) * d;
      if (i1 == j) g += lambda * d;
    }
    uint o = p.offset_dst + i;
    dx[o] = ACCUMULATE ? dx[o] + g : g;
  }
}
