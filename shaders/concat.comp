#version 450
#extension GL_GOOGLE_include_directive : require
// Strided row copy: row r of `row_length` floats goes from src[src_offset + r * src_stride]
// to dst[dst_offset + r * dst_stride] (added when ACCUMULATE). Concatenation along channels
// copies each input's N rows of C_i * T into its slice of the output rows of C * T; a split
// (the backward of concat) copies the other way.
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) readonly buffer Src { float src[]; };
layout(binding = 1) buffer Dst { float dst[]; };
#include "concat_push.h"

void main() {
  uint count = p.rows * p.row_length;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < count; i += stride) {
    uint r = i / p.row_length;
    uint k = i - r * p.row_length;
    float v = src[p.src_offset + r * p.src_stride + k];
    uint o = p.dst_offset + r * p.dst_stride + k;
    dst[o] = ACCUMULATE ? dst[o] + v : v;
  }
}
