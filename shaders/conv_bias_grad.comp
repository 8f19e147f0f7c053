#version 450
// Bias gradient of a convolution or linear layer: db[o] += sum_{n,t} dy[n][o][t], one
// invocation per channel summing in a fixed order (deterministic, no atomics).
layout(local_size_x = 64) in;
layout(binding = 0) readonly buffer Grad { float dy[]; };
layout(binding = 1) buffer BiasGrad { float db[]; };
layout(push_constant) uniform Shape {
  uint N, O, T;  // dy is N x O x T
  uint offset_dy, offset_db;
} p;

void main() {
  uint o = gl_GlobalInvocationID.x;
  if (o >= p.O) return;
  float sum = 0.0;
  for (uint n = 0; n < p.N; ++n) {
    uint at = p.offset_dy + (n * p.O + o) * p.T;
    for (uint t = 0; t < p.T; ++t) sum += dy[at + t];
  }
  db[p.offset_db + o] += sum;
}
