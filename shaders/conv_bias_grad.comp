#version 450
#extension GL_GOOGLE_include_directive : require
// Bias gradient of a convolution or linear layer: db[o] += sum_{n,t} dy[n][o][t]. One
// invocation per (channel, split) sums its fixed stretch of the N * T terms in order
// (deterministic, no atomics; serial sums beat a tree of barriers on CPU drivers). Unsplit,
// it adds the sum to db; split, it stores it in slice `split` of a scratch buffer bound as
// the output, and reduce_partials.comp adds the slices in order.
layout(local_size_x = 64) in;
layout(constant_id = 0) const bool SPLIT = false;
layout(binding = 0) uniform samplerBuffer Grad;
layout(binding = 1) buffer BiasGrad { float db[]; };
#include "conv_bias_grad_push.h"
#include "texel_reads.glsl"

void main() {
  uint o = gl_GlobalInvocationID.x, split = gl_WorkGroupID.y;
  if (o >= p.O) return;
  uint begin = split * p.chunk, end = min(p.N * p.T, begin + p.chunk);
  uint n = begin / p.T, t = begin - n * p.T;
  float sum = 0.0;
  for (uint m = begin; m < end; ++m) {
    sum += read_float(Grad, p.offset_dy + (n * p.O + o) * p.T + t);
    if (++t == p.T) {
      t = 0;
      ++n;
    }
  }
  if (SPLIT)
    db[split * p.O + o] = sum;
  else
    db[p.offset_db + o] += sum;
}
