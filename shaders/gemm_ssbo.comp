#version 450
#extension GL_GOOGLE_include_directive : require
// GEMM with A and B in storage buffers: the fallback where operands exceed the device's
// texel-buffer limit. VEC_A / VEC_B must be false.

layout(binding = 0) readonly buffer InA { float A[]; };
layout(binding = 1) readonly buffer InB { float B[]; };

float fetch_a(uint i);
float fetch_b(uint i);
vec4 fetch_a4(uint i4);
vec4 fetch_b4(uint i4);

#include "gemm_matrix.glsl"

float fetch_a(uint i) { return A[i]; }
float fetch_b(uint i) { return B[i]; }
vec4 fetch_a4(uint i4) { return vec4(A[4 * i4], A[4 * i4 + 1], A[4 * i4 + 2], A[4 * i4 + 3]); }
vec4 fetch_b4(uint i4) { return vec4(B[4 * i4], B[4 * i4 + 1], B[4 * i4 + 2], B[4 * i4 + 3]); }
