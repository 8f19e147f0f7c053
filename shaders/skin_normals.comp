#version 450
// Per-vertex normals of the posed mesh: the sum of the area-weighted normals (b - a) x (c - a)
// of the faces around each vertex, in the fixed order of the precomputed vertex->face list,
// normalised. Every vertex gathers on its own, so the result is deterministic without
// atomics. Writes the interleaved vertex buffer [T, V, 6]: position, then normal.
layout(local_size_x = 64) in;

layout(binding = 0) uniform samplerBuffer positions;  // [T, V] vec4 (xyz, 1)
layout(binding = 1) readonly buffer FaceOffsets { uint face_offsets[]; };  // [V + 1]
// The corners a, b, c of each face around each vertex, as floats (exact below 2^24) so that
// they come through the texel path, which CPU drivers serve much faster than storage loads.
layout(binding = 2) uniform samplerBuffer corners;
layout(binding = 3) writeonly buffer Vertices { float vertices[]; };  // [T, V, 6]

layout(push_constant) uniform Push {
  uint vertex_count;
} p;

void main() {
  uint v = gl_GlobalInvocationID.x, t = gl_GlobalInvocationID.y;
  if (v >= p.vertex_count) return;
  int frame = int(t * p.vertex_count);
  vec3 n = vec3(0.0);
  uint end = face_offsets[v + 1u];
  for (uint e = face_offsets[v]; e < end; ++e) {
    ivec3 f = ivec3(texelFetch(corners, int(e)).xyz);
    vec3 a = texelFetch(positions, frame + f.x).xyz;
    vec3 b = texelFetch(positions, frame + f.y).xyz;
    vec3 c = texelFetch(positions, frame + f.z).xyz;
    n += cross(b - a, c - a);
  }
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0);
  vec3 x = texelFetch(positions, frame + int(v)).xyz;
  uint o = (t * p.vertex_count + v) * 6u;
  vertices[o] = x.x;
  vertices[o + 1u] = x.y;
  vertices[o + 2u] = x.z;
  vertices[o + 3u] = n.x;
  vertices[o + 4u] = n.y;
  vertices[o + 5u] = n.z;
}
