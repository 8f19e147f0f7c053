// The push constants of gemm.comp and gemm_ssbo.comp (through gemm_matrix.glsl), shared by
// the shaders and runtime/gemm.cpp.
#ifndef VKG_SHADERS_GEMM_PUSH_H
#define VKG_SHADERS_GEMM_PUSH_H

#include "push_block.h"

VKG_PUSH_BEGIN(GemmPush)
  uint M, N, K;
  uint lda, ldb, ldc;
  uint offset_a, offset_b, offset_c;  // elements, each from its binding's start
  uint stride_a, stride_b, stride_c;  // elements between batch entries
  float alpha, beta;
VKG_PUSH_END(GemmPush)

#endif
