#version 450
#extension GL_GOOGLE_include_directive : require
// Bias gradient of a convolution or linear layer: db[o] += sum_{n,t} dy[n][o][t]. One
// workgroup per (channel, split): its 256 invocations sum a fixed stretch of the N * T
// terms in a fixed order and a tree reduction adds them (deterministic, no atomics).
// Unsplit, the workgroup adds its sum to db; split, it stores it in slice `split` of a
// scratch buffer bound as the output, and reduce_partials.comp adds the slices in order.
#include "workgroup_sum.glsl"

layout(local_size_x = 256) in;
layout(constant_id = 0) const bool SPLIT = false;
layout(binding = 0) readonly buffer Grad { float dy[]; };
layout(binding = 1) buffer BiasGrad { float db[]; };
layout(push_constant) uniform Shape {
  uint N, O, T;  // dy is N x O x T
  uint offset_dy, offset_db;
  uint chunk;  // terms per split
} p;

void main() {
  uint o = gl_WorkGroupID.x, split = gl_WorkGroupID.y;
  uint count = p.N * p.T;
  uint begin = split * p.chunk, end = min(count, begin + p.chunk);
  float sum = 0.0;
  for (uint m = begin + gl_LocalInvocationID.x; m < end; m += 256) {
    uint n = m / p.T, t = m - n * p.T;
    sum += dy[p.offset_dy + (n * p.O + o) * p.T + t];
  }
  float total = workgroup_sum(sum);
  if (gl_LocalInvocationID.x != 0) return;
  if (SPLIT)
    db[split * p.O + o] = total;
  else
    db[p.offset_db + o] += total;
}
