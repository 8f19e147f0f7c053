#version 450
// dx = dy * (x > 0 ? 1 : slope), written or added to dx (ACCUMULATE) so that gradients
// from several consumers sum without a separate pass.
layout(local_size_x = 256) in;
layout(constant_id = 0) const bool ACCUMULATE = false;
layout(binding = 0) readonly buffer In { float x[]; };
layout(binding = 1) readonly buffer Grad { float dy[]; };
layout(binding = 2) buffer GradIn { float dx[]; };
layout(push_constant) uniform Params {
  uint count;
  float slope;
} p;

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float g = x[i] > 0.0 ? dy[i] : p.slope * dy[i];
    dx[i] = ACCUMULATE ? dx[i] + g : g;
  }
}
