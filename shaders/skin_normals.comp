#version 450
// Per-vertex normals of the posed mesh: the sum of the (area-weighted) normals of the faces
// around each vertex, in the fixed order of the precomputed vertex->face list, normalised.
// Every vertex gathers on its own, so the result is deterministic without atomics.
layout(local_size_x = 64) in;

layout(binding = 0) buffer Vertices { float vertices[]; };  // [T, V, 6]: reads xyz, writes n
layout(binding = 1) readonly buffer FaceOffsets { uint face_offsets[]; };  // [V + 1]
layout(binding = 2) readonly buffer VertexFaces { uint vertex_faces[]; };
layout(binding = 3) readonly buffer Faces { uint faces[]; };  // [F, 3]

layout(push_constant) uniform Push {
  uint vertex_count;
} p;

vec3 position(uint frame_base, uint v) {
  uint o = frame_base + 6u * v;
  return vec3(vertices[o], vertices[o + 1u], vertices[o + 2u]);
}

void main() {
  uint v = gl_GlobalInvocationID.x, t = gl_GlobalInvocationID.y;
  if (v >= p.vertex_count) return;
  uint frame_base = t * p.vertex_count * 6u;
  vec3 n = vec3(0.0);
  uint end = face_offsets[v + 1u];
  for (uint e = face_offsets[v]; e < end; ++e) {
    uint f = 3u * vertex_faces[e];
    vec3 a = position(frame_base, faces[f]);
    vec3 b = position(frame_base, faces[f + 1u]);
    vec3 c = position(frame_base, faces[f + 2u]);
    n += cross(b - a, c - a);
  }
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0);
  uint o = frame_base + 6u * v + 3u;
  vertices[o] = n.x;
  vertices[o + 1u] = n.y;
  vertices[o + 2u] = n.z;
}
