#version 450
#extension GL_GOOGLE_include_directive : require
// An RGBA8 frame to yuv420p as ffmpeg's rawvideo reads it (the Y plane, then U, then V, each
// tightly packed): BT.601 with limited range (Y 16-235, chroma 16-240), the matrix and range
// swscale gives an RGB input by default; each chroma sample from the mean of its 2x2 pixels.
// Integer arithmetic (16-bit fixed-point coefficients, rounded to nearest) so the CPU
// reference (render/reference/yuv420.h) agrees to the bit. Alpha is ignored. One invocation
// converts an 8x2 block: two 32-bit words of Y in each of its rows, one word of U and one of
// V; a width that is a multiple of 8 keeps every row of every plane on whole words.
layout(local_size_x = 16, local_size_y = 4) in;
layout(binding = 0) readonly buffer Src { uint src[]; };
layout(binding = 1) writeonly buffer Dst { uint dst[]; };
#include "yuv420_push.h"

ivec3 rgb(uint texel) {
  return ivec3(int(texel & 255u), int((texel >> 8) & 255u), int((texel >> 16) & 255u));
}

uint luma(ivec3 c) {
  return uint((16829 * c.r + 33039 * c.g + 6416 * c.b + (16 << 16) + (1 << 15)) >> 16);
}

// From the sum of a 2x2 block.
uint chroma_u(ivec3 s) {
  return uint((-9714 * s.r - 19070 * s.g + 28784 * s.b + (128 << 18) + (1 << 17)) >> 18);
}
uint chroma_v(ivec3 s) {
  return uint((28784 * s.r - 24103 * s.g - 4681 * s.b + (128 << 18) + (1 << 17)) >> 18);
}

void main() {
  if (gl_GlobalInvocationID.x >= p.blocks || gl_GlobalInvocationID.y >= p.pairs) return;
  uint block = p.first_block + gl_GlobalInvocationID.x;
  uint y = 2u * (p.first_pair + gl_GlobalInvocationID.y), x = 8u * block;
  uint top = p.offset_src + y * p.width + x, below = top + p.width;
  uint words = p.width / 4u;  // of a Y row
  uint u = 0u, v = 0u;
  for (uint half_block = 0u; half_block < 2u; ++half_block) {
    uint y_top = 0u, y_below = 0u;
    for (uint i = 0u; i < 4u; i += 2u) {
      uint k = 4u * half_block + i;
      ivec3 a = rgb(src[top + k]), b = rgb(src[top + k + 1u]);
      ivec3 c = rgb(src[below + k]), d = rgb(src[below + k + 1u]);
      y_top |= (luma(a) | (luma(b) << 8)) << (8u * i);
      y_below |= (luma(c) | (luma(d) << 8)) << (8u * i);
      uint shift = 8u * (2u * half_block + i / 2u);
      u |= chroma_u(a + b + c + d) << shift;
      v |= chroma_v(a + b + c + d) << shift;
    }
    dst[p.offset_dst + y * words + 2u * block + half_block] = y_top;
    dst[p.offset_dst + (y + 1u) * words + 2u * block + half_block] = y_below;
  }
  uint quarter_words = p.width * p.height / 16u;  // of a chroma plane
  uint at = p.offset_dst + p.height * words + (y / 2u) * (p.width / 8u) + block;
  dst[at] = u;
  dst[at + quarter_words] = v;
}
