#version 450
// Repeat over time: x of rows (N x C) -> y of rows x T, y[r, t] = x[r].
layout(local_size_x = 256) in;
layout(binding = 0) readonly buffer X { float x[]; };
layout(binding = 1) writeonly buffer Y { float y[]; };
layout(push_constant) uniform Params {
  uint rows, time;
  uint offset_x, offset_y;
} p;

void main() {
  uint count = p.rows * p.time;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < count; i += stride)
    y[p.offset_y + i] = x[p.offset_x + i / p.time];
}
