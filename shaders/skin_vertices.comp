#version 450
// Linear blend skinning: each vertex blends only its non-zero joint transforms (a compact
// per-vertex list made on upload), applies the blend to its shaped and pose-corrected rest
// position and adds the frame's translation. Writes [T, V] vec4 positions (w = 1), which the
// normals and joints kernels read through a texel view.
layout(local_size_x = 64) in;

layout(binding = 0) readonly buffer Posed { float v_posed[]; };  // [T, row_stride]
layout(binding = 1) uniform samplerBuffer A;  // [T, 55, 3] vec4 rows
layout(binding = 2) readonly buffer WeightOffsets { uint weight_offsets[]; };  // [V + 1]
layout(binding = 3) readonly buffer Weights { uvec2 weights[]; };  // (joint, float bits)
layout(binding = 4) readonly buffer Translation { float trans[]; };  // [T, 3]
layout(binding = 5) writeonly buffer Positions { vec4 positions[]; };  // [T, V]

layout(push_constant) uniform Push {
  uint vertex_count;
  uint row_stride;
} p;

void main() {
  uint v = gl_GlobalInvocationID.x, t = gl_GlobalInvocationID.y;
  if (v >= p.vertex_count) return;
  vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
  uint end = weight_offsets[v + 1u];
  for (uint e = weight_offsets[v]; e < end; ++e) {
    uvec2 entry = weights[e];
    float w = uintBitsToFloat(entry.y);
    int row = int((t * 55u + entry.x) * 3u);
    r0 += w * texelFetch(A, row);
    r1 += w * texelFetch(A, row + 1);
    r2 += w * texelFetch(A, row + 2);
  }
  uint q = t * p.row_stride + 3u * v;
  vec4 x = vec4(v_posed[q], v_posed[q + 1u], v_posed[q + 2u], 1.0);
  vec3 tr = vec3(trans[3u * t], trans[3u * t + 1u], trans[3u * t + 2u]);
  positions[t * p.vertex_count + v] = vec4(vec3(dot(r0, x), dot(r1, x), dot(r2, x)) + tr, 1.0);
}
