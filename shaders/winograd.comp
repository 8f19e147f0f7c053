#version 450
#extension GL_GOOGLE_include_directive : require
// A Conv1d with 3 taps, stride 1 and padding 1 by Winograd's minimal filtering F(4, 3)
// (Lavin and Gray, "Fast Algorithms for Convolutional Neural Networks", 2016, with their
// interpolation points 0, 1, -1, 2, -2): each tile of four outputs y[4s .. 4s + 3] of a row
// comes from the six inputs d_i = x[4s - 1 + i] (zero outside the row) as
//   y = A^T [(G g) * (B^T d)]
// with the matrices spelled out in the functions below, so that, per component u < 6, the
// sum over input channels is one GEMM
//   M_u [C_out x N*S] = U_u [C_out x C_in] * V_u [C_in x N*S]   (S = T / 4 tiles)
// with 6 products per 4 outputs instead of 12. Three stages of this file surround the
// batched GEMM (runtime/gemm.h):
//   WEIGHTS  U[u][o][c] = (G g)_u of the taps g of w[o][c][:]; FLIPPED takes the taps of
//            w[c][o][2 - j] instead (a weight C_in x C_out x 3 read as the transposed, flipped
//            kernel: the input gradient of a stride-1, padding-1 convolution is that
//            convolution of the output gradient)
//   INPUT    V[u][c][n][s] = (B^T d)_u of row (n, c) of x
//   OUTPUT   y[n][o][4s + r] = (A^T m)_r (+ bias[o]) of M[u][o][n][s], written or added
// The weight gradient is the same algebra transposed, dL/dg = G^T [(A dy) * (B^T d)] summed
// over tiles and samples: per u one GEMM dU_u [C_out x C_in] = P_u [C_out x N*S] * V_u^T,
//   OUTPUT_GRADIENT  P[u][o][n][s] = (A dy)_u of the tile dy[n][o][4s .. 4s + 3]
//   WEIGHT_GRADIENT  dw[o][c][:] += G^T dU[:][o][c]
// V's, M's and P's rows are (channel, n), so each plane is one GEMM operand. The stages on
// rows of frames take four tiles (sixteen frames) per invocation through vec4 views: T is a
// multiple of 16 and x, y, dy start on multiples of four floats (nn/ops/winograd.h checks).
// On the decoders' layers the fp32 result stays within 6e-7 of sum |w| |x| (measured in a
// float32 simulation of these stages against a float64 direct convolution).
layout(local_size_x = 256) in;
layout(constant_id = 0) const uint STAGE = 0;
const uint WEIGHTS = 0, INPUT = 1, OUTPUT = 2, OUTPUT_GRADIENT = 3, WEIGHT_GRADIENT = 4;
layout(constant_id = 1) const bool FLIPPED = false;
layout(constant_id = 2) const bool HAS_BIAS = false;
layout(constant_id = 3) const bool ACCUMULATE = false;
layout(binding = 0) uniform samplerBuffer Src4;
layout(binding = 1) uniform samplerBuffer Bias;
layout(binding = 2) buffer Dst { float dst[]; };
layout(binding = 2) buffer Dst4 { vec4 dst4[]; };
#include "winograd_push.h"
#include "fastdiv.glsl"
#include "texel_reads.glsl"

const uint COMPONENTS = 6;

// Element i of the stage as (row, column): weights and their gradient by (o, c), the others
// by groups of four tiles.
uvec2 row_and_column(uint i) {
  uint row = fast_div(i, p.mul_columns, p.shifts_columns);
  bool by_weight = STAGE == WEIGHTS || STAGE == WEIGHT_GRADIENT;
  return uvec2(row, i - row * (by_weight ? p.in_channels : p.tiles / 4));
}

// A (channel, n) row of V, M or P as its channel and n.
uvec2 channel_and_sample(uint row) {
  uint channel = fast_div(row, p.mul_batch, p.shifts_batch);
  return uvec2(channel, row - channel * p.batch);
}

// U = G g.
void transform_weights(uint i) {
  uvec2 oc = row_and_column(i);
  uint o = oc.x, c = oc.y, ci = p.in_channels, co = p.out_channels;
  uint at = p.offset_src + (FLIPPED ? (c * co + o) * 3 : i * 3);
  float g0 = read_quad_float(Src4, at + (FLIPPED ? 2 : 0)), g1 = read_quad_float(Src4, at + 1),
        g2 = read_quad_float(Src4, at + (FLIPPED ? 0 : 2));
  float u[COMPONENTS] = {g0 / 4.0,
                         -(g0 + g1 + g2) / 6.0,
                         -(g0 - g1 + g2) / 6.0,
                         g0 / 24.0 + g1 / 12.0 + g2 / 6.0,
                         g0 / 24.0 - g1 / 12.0 + g2 / 6.0,
                         g2};
  uint plane = co * ci;
  for (uint k = 0; k < COMPONENTS; ++k) dst[p.offset_dst + k * plane + i] = u[k];
}

// V = B^T d for tiles 4q .. 4q + 3 of a row of x (frames 16q - 1 .. 16q + 16).
void transform_input(uint i) {
  uvec2 rq = row_and_column(i);
  uvec2 cn = channel_and_sample(rq.x);
  uint first = p.offset_src + (cn.y * p.in_channels + cn.x) * p.frames + 16 * rq.y;
  uint q = first / 4;
  vec4 a = texelFetch(Src4, int(q)), b = texelFetch(Src4, int(q + 1)),
       c = texelFetch(Src4, int(q + 2)), e = texelFetch(Src4, int(q + 3));
  float before = rq.y > 0 ? read_quad_float(Src4, first - 1) : 0.0;
  float after = 16 * rq.y + 16 < p.frames ? read_quad_float(Src4, first + 16) : 0.0;
  // Input i of each of the four tiles.
  vec4 d0 = vec4(before, a.w, b.w, c.w), d1 = vec4(a.x, b.x, c.x, e.x);
  vec4 d2 = vec4(a.y, b.y, c.y, e.y), d3 = vec4(a.z, b.z, c.z, e.z);
  vec4 d4 = vec4(a.w, b.w, c.w, e.w), d5 = vec4(b.x, c.x, e.x, after);
  vec4 v[COMPONENTS] = {4.0 * d0 - 5.0 * d2 + d4,
                        -4.0 * (d1 + d2) + d3 + d4,
                        4.0 * (d1 - d2) - d3 + d4,
                        2.0 * (d3 - d1) - d2 + d4,
                        2.0 * (d1 - d3) - d2 + d4,
                        4.0 * d1 - 5.0 * d3 + d5};
  for (uint k = 0; k < COMPONENTS; ++k) dst4[p.offset_dst / 4 + k * p.count + i] = v[k];
}

// y = A^T m for tiles 4q .. 4q + 3: frames 16q .. 16q + 15 of a row of y.
void transform_output(uint i) {
  uvec2 rq = row_and_column(i);
  uvec2 on = channel_and_sample(rq.x);
  uint at = p.offset_src / 4 + i;
  vec4 m[COMPONENTS];
  for (uint k = 0; k < COMPONENTS; ++k) m[k] = texelFetch(Src4, int(at + k * p.count));
  float b = HAS_BIAS ? read_float(Bias, p.offset_bias + on.x) : 0.0;
  // Output r of each of the four tiles.
  vec4 y0 = m[0] + m[1] + m[2] + m[3] + m[4] + b;
  vec4 y1 = m[1] - m[2] + 2.0 * (m[3] - m[4]) + b;
  vec4 y2 = m[1] + m[2] + 4.0 * (m[3] + m[4]) + b;
  vec4 y3 = m[1] - m[2] + 8.0 * (m[3] - m[4]) + m[5] + b;
  uint to = (p.offset_dst + (on.y * p.out_channels + on.x) * p.frames) / 4 + 4 * rq.y;
  for (uint t = 0; t < 4; ++t) {
    vec4 frames = vec4(y0[t], y1[t], y2[t], y3[t]);
    dst4[to + t] = ACCUMULATE ? dst4[to + t] + frames : frames;
  }
}

// P = A dy for tiles 4q .. 4q + 3 of a row of dy.
void transform_output_gradient(uint i) {
  uvec2 rq = row_and_column(i);
  uvec2 on = channel_and_sample(rq.x);
  uint first = (p.offset_src + (on.y * p.out_channels + on.x) * p.frames) / 4 + 4 * rq.y;
  vec4 a = texelFetch(Src4, int(first)), b = texelFetch(Src4, int(first + 1)),
       c = texelFetch(Src4, int(first + 2)), e = texelFetch(Src4, int(first + 3));
  // Output gradient r of each of the four tiles.
  vec4 g0 = vec4(a.x, b.x, c.x, e.x), g1 = vec4(a.y, b.y, c.y, e.y);
  vec4 g2 = vec4(a.z, b.z, c.z, e.z), g3 = vec4(a.w, b.w, c.w, e.w);
  vec4 pu[COMPONENTS] = {g0,
                         g0 + g1 + g2 + g3,
                         g0 - g1 + g2 - g3,
                         g0 + 2.0 * g1 + 4.0 * g2 + 8.0 * g3,
                         g0 - 2.0 * g1 + 4.0 * g2 - 8.0 * g3,
                         g3};
  for (uint k = 0; k < COMPONENTS; ++k) dst4[p.offset_dst / 4 + k * p.count + i] = pu[k];
}

// dw += G^T dU.
void transform_weight_gradient(uint i) {
  uint plane = p.out_channels * p.in_channels;
  float u[COMPONENTS];
  for (uint k = 0; k < COMPONENTS; ++k) u[k] = read_quad_float(Src4, p.offset_src + k * plane + i);
  float g[3] = {u[0] / 4.0 - (u[1] + u[2]) / 6.0 + (u[3] + u[4]) / 24.0,
                (u[2] - u[1]) / 6.0 + (u[3] - u[4]) / 12.0,
                (u[3] + u[4] - u[1] - u[2]) / 6.0 + u[5]};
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
