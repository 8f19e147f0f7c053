#version 450
#extension GL_GOOGLE_include_directive : require
// Strided row copy: row r of `row_length` floats goes from src[src_offset + r * src_stride]
// to dst[dst_offset + r * dst_stride] (added when ACCUMULATE). Concatenation along channels
// copies each input's N rows of C_i * T into its slice of the output rows of C * T; a split
// (the backward of concat) copies the other way. The grid's y walks the rows, so no
// invocation divides; a row whose two ends start on multiples of four moves four values per
// access (quads.glsl).
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) uniform samplerBuffer Src4;
layout(binding = 1) buffer Dst { float dst[]; };
layout(binding = 1) buffer Dst4 { vec4 dst4[]; };
#include "concat_push.h"
#include "quads.glsl"

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint r = gl_WorkGroupID.y; r < p.rows; r += gl_NumWorkGroups.y) {
    uint from = p.src_offset + r * p.src_stride, to = p.dst_offset + r * p.dst_stride;
    uint quads = quads_of(p.row_length, from | to);
    for (uint q = gl_GlobalInvocationID.x; q < quads; q += stride) {
      vec4 v = texelFetch(Src4, int(from / 4 + q));
      uint o = to / 4 + q;
      dst4[o] = ACCUMULATE ? dst4[o] + v : v;
    }
    for (uint k = quads * 4 + gl_GlobalInvocationID.x; k < p.row_length; k += stride) {
      float v = read_quad_float(Src4, from + k);
      uint o = to + k;
      dst[o] = ACCUMULATE ? dst[o] + v : v;
    }
  }
}
