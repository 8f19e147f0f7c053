#version 450
#extension GL_GOOGLE_include_directive : require
// GEMM with A and B read through uniform texel buffers: one float a texel (R32F view) or,
// where alignment allows (VEC_A / VEC_B), four (RGBA32F view). Texel fetches are much
// cheaper than storage-buffer loads on lavapipe.

layout(binding = 0) uniform samplerBuffer A;
layout(binding = 1) uniform samplerBuffer B;

float fetch_a(uint i);
float fetch_b(uint i);
vec4 fetch_a4(uint i4);
vec4 fetch_b4(uint i4);

#include "gemm_matrix.glsl"

float fetch_a(uint i) { return VEC_A ? texelFetch(A, int(i >> 2))[i & 3u] : texelFetch(A, int(i)).x; }
float fetch_b(uint i) { return VEC_B ? texelFetch(B, int(i >> 2))[i & 3u] : texelFetch(B, int(i)).x; }
vec4 fetch_a4(uint i4) { return texelFetch(A, int(i4)); }
vec4 fetch_b4(uint i4) { return texelFetch(B, int(i4)); }
