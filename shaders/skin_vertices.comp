#version 450
// Linear blend skinning: each vertex blends only its non-zero joint transforms (a compact
// per-vertex list made on upload), applies the blend to its shaped and pose-corrected rest
// position and adds the frame's translation. Writes [T, V] vec4 positions (w = 1), which the
// normals and joints kernels read through a texel view.
layout(local_size_x = 64) in;

// Everything is read through texel views (CPU drivers serve them much faster than storage
// loads); the weight list holds (joint, weight, 0, 0) per entry, the joint exact as a float.
layout(binding = 0) uniform samplerBuffer v_posed;      // [T, row_stride] floats
layout(binding = 1) uniform samplerBuffer A;            // [T, 55, 3] vec4 rows
layout(binding = 2) readonly buffer WeightOffsets { uint weight_offsets[]; };  // [V + 1]
layout(binding = 3) uniform samplerBuffer weights;      // (joint, weight, 0, 0)
layout(binding = 4) uniform samplerBuffer trans;        // [T, 3] floats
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
    vec2 entry = texelFetch(weights, int(e)).xy;
    float w = entry.y;
    int row = int((t * 55u + uint(entry.x)) * 3u);
    r0 += w * texelFetch(A, row);
    r1 += w * texelFetch(A, row + 1);
    r2 += w * texelFetch(A, row + 2);
  }
  int q = int(t * p.row_stride + 3u * v);
  vec4 x = vec4(texelFetch(v_posed, q).x, texelFetch(v_posed, q + 1).x,
                texelFetch(v_posed, q + 2).x, 1.0);
  int f = int(3u * t);
  vec3 tr = vec3(texelFetch(trans, f).x, texelFetch(trans, f + 1).x, texelFetch(trans, f + 2).x);
  positions[t * p.vertex_count + v] = vec4(vec3(dot(r0, x), dot(r1, x), dot(r2, x)) + tr, 1.0);
}
