#version 450
#extension GL_GOOGLE_include_directive : require
// A Conv1d with 3 taps, stride 1 and padding 1 by Winograd's minimal filtering F(2, 3)
// (Lavin and Gray, "Fast Algorithms for Convolutional Neural Networks", 2016): each pair of
// outputs y[2s], y[2s + 1] of a row comes from the four inputs d_i = x[2s - 1 + i] (zero
// outside the row) as
//   y = A^T [(G g) * (B^T d)],  G g = (g0, (g0 + g1 + g2) / 2, (g0 - g1 + g2) / 2, g2),
//   B^T d = (d0 - d2, d1 + d2, d2 - d1, d1 - d3),  A^T m = (m0 + m1 + m2, m1 - m2 - m3),
// so that, per component u, the sum over input channels is one GEMM
//   M_u [C_out x N*S] = U_u [C_out x C_in] * V_u [C_in x N*S]   (S = T / 2 pairs)
// with 4 products per pair of outputs instead of 6. Three stages of this file surround the
// batched GEMM (runtime/gemm.h):
//   WEIGHTS  U[u][o][c] = (G g)_u of the taps g of w[o][c][:]; FLIPPED takes the taps of
//            w[c][o][2 - j] instead (a weight C_in x C_out x 3 read as the transposed, flipped
//            kernel: the input gradient of a stride-1, padding-1 convolution is that
//            convolution of the output gradient)
//   INPUT    V[u][c][n][s] = (B^T d)_u of row (n, c) of x
//   OUTPUT   y[n][o][2s + r] = (A^T m)_r (+ bias[o]) of M[u][o][n][s], written or added
// The weight gradient is the same algebra transposed, dL/dg = G^T [(A dy) * (B^T d)] summed
// over pairs and samples: per u one GEMM dU_u [C_out x C_in] = P_u [C_out x N*S] * V_u^T,
//   OUTPUT_GRADIENT  P[u][o][n][s] = (A dy)_u = (dy0, dy0 + dy1, dy0 - dy1, -dy1) of the pair
//                    dy0, dy1 = dy[n][o][2s], dy[n][o][2s + 1]
//   WEIGHT_GRADIENT  dw[o][c][:] += G^T dU[:][o][c]
//                    = (dU0 + (dU1 + dU2) / 2, (dU1 - dU2) / 2, (dU1 + dU2) / 2 + dU3)
// V's and M's rows are (channel, n), so each plane is one GEMM operand. The input and output
// stages take four pairs (eight frames) per invocation through vec4 views: T is a multiple
// of 8 and x, y start on multiples of four floats (nn/ops/winograd.h checks).
layout(local_size_x = 256) in;
layout(constant_id = 0) const uint STAGE = 0;
const uint WEIGHTS = 0, INPUT = 1, OUTPUT = 2, OUTPUT_GRADIENT = 3, WEIGHT_GRADIENT = 4;
layout(constant_id = 1) const bool FLIPPED = false;
layout(constant_id = 2) const bool HAS_BIAS = false;
layout(constant_id = 3) const bool ACCUMULATE = false;
layout(binding = 0) readonly buffer Src { float src[]; };
layout(binding = 0) readonly buffer Src4 { vec4 src4[]; };
layout(binding = 1) readonly buffer Bias { float bias[]; };
layout(binding = 2) buffer Dst { float dst[]; };
layout(binding = 2) buffer Dst4 { vec4 dst4[]; };
#include "winograd_push.h"
#include "fastdiv.glsl"

// Element i of the stage as (row, column): weights and their gradient by (o, c), the others
// by quads of pairs.
uvec2 row_and_column(uint i) {
  uint row = fast_div(i, p.mul_columns, p.shifts_columns);
  bool by_weight = STAGE == WEIGHTS || STAGE == WEIGHT_GRADIENT;
  return uvec2(row, i - row * (by_weight ? p.in_channels : p.tiles / 4));
}

// A (channel, n) row of V or M as its channel and n.
uvec2 channel_and_sample(uint row) {
  uint channel = fast_div(row, p.mul_batch, p.shifts_batch);
  return uvec2(channel, row - channel * p.batch);
}

void transform_weights(uint i) {
  uvec2 oc = row_and_column(i);
  uint o = oc.x, c = oc.y, ci = p.in_channels, co = p.out_channels;
  uint at = p.offset_src + (FLIPPED ? (c * co + o) * 3 : i * 3);
  float g0 = src[at + (FLIPPED ? 2 : 0)], g1 = src[at + 1], g2 = src[at + (FLIPPED ? 0 : 2)];
  uint plane = co * ci, to = p.offset_dst + i;
  dst[to] = g0;
  dst[to + plane] = 0.5 * (g0 + g1 + g2);
  dst[to + 2 * plane] = 0.5 * (g0 - g1 + g2);
  dst[to + 3 * plane] = g2;
}

// Quad i: pairs 4q .. 4q + 3 of a row of x, from its frames 8q - 1 .. 8q + 8.
void transform_input(uint i) {
  uvec2 rq = row_and_column(i);
  uvec2 cn = channel_and_sample(rq.x);
  uint first = p.offset_src + (cn.y * p.in_channels + cn.x) * p.frames + 8 * rq.y;
  vec4 a = src4[first / 4], b = src4[first / 4 + 1];
  float before = rq.y > 0 ? src[first - 1] : 0.0;
  float after = 8 * rq.y + 8 < p.frames ? src[first + 8] : 0.0;
  // Frame 2s + j - 1 of each of the four pairs, for j = 0 .. 3.
  vec4 d0 = vec4(before, a.y, a.w, b.y), d1 = vec4(a.x, a.z, b.x, b.z);
  vec4 d2 = vec4(a.y, a.w, b.y, b.w), d3 = vec4(a.z, b.x, b.z, after);
  uint plane = p.count, to = p.offset_dst / 4 + i;
  dst4[to] = d0 - d2;
  dst4[to + plane] = d1 + d2;
  dst4[to + 2 * plane] = d2 - d1;
  dst4[to + 3 * plane] = d1 - d3;
}

// Quad i of M: frames 8q .. 8q + 7 of a row of y.
void transform_output(uint i) {
  uvec2 rq = row_and_column(i);
  uvec2 on = channel_and_sample(rq.x);
  uint plane = p.count, at = p.offset_src / 4 + i;
  vec4 m0 = src4[at], m1 = src4[at + plane], m2 = src4[at + 2 * plane], m3 = src4[at + 3 * plane];
  float b = HAS_BIAS ? bias[p.offset_bias + on.x] : 0.0;
  vec4 even = m0 + m1 + m2 + b, odd = m1 - m2 - m3 + b;  // y[2s], y[2s + 1] of the four pairs
  uint to = (p.offset_dst + (on.y * p.out_channels + on.x) * p.frames) / 4 + 2 * rq.y;
  vec4 lo = vec4(even.x, odd.x, even.y, odd.y), hi = vec4(even.z, odd.z, even.w, odd.w);
  dst4[to] = ACCUMULATE ? dst4[to] + lo : lo;
  dst4[to + 1] = ACCUMULATE ? dst4[to + 1] + hi : hi;
}

// Quad i of P: frames 8q .. 8q + 7 of a row of dy.
void transform_output_gradient(uint i) {
  uvec2 rq = row_and_column(i);
  uvec2 on = channel_and_sample(rq.x);
  uint first = (p.offset_src + (on.y * p.out_channels + on.x) * p.frames) / 4 + 2 * rq.y;
  vec4 lo = src4[first], hi = src4[first + 1];
  vec4 dy0 = vec4(lo.x, lo.z, hi.x, hi.z), dy1 = vec4(lo.y, lo.w, hi.y, hi.w);
  uint plane = p.count, to = p.offset_dst / 4 + i;
  dst4[to] = dy0;
  dst4[to + plane] = dy0 + dy1;
  dst4[to + 2 * plane] = dy0 - dy1;
  dst4[to + 3 * plane] = -dy1;
}

void transform_weight_gradient(uint i) {
  uint plane = p.out_channels * p.in_channels, at = p.offset_src + i;
  float u0 = src[at], u1 = src[at + plane], u2 = src[at + 2 * plane], u3 = src[at + 3 * plane];
  float g[3] = {u0 + 0.5 * (u1 + u2), 0.5 * (u1 - u2), 0.5 * (u1 + u2) + u3};
  uint to = p.offset_dst + i * 3;
  for (uint j = 0; j < 3; ++j) dst[to + j] += g[j];
}

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    if (STAGE == WEIGHTS)
      transform_weights(i);
    else if (STAGE == INPUT)
      transform_input(i);
    else if (STAGE == OUTPUT)
      transform_output(i);
    else if (STAGE == OUTPUT_GRADIENT)
      transform_output_gradient(i);
    else
      transform_weight_gradient(i);
  }
}
