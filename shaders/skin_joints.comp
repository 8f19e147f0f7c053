#version 450
// Joints 55..126 of the 127-joint set: each a barycentric point of three posed vertices
// (a vertex joint is one vertex with weight 1), taken before translation like the
// reference and translated last.
layout(local_size_x = 64) in;

layout(binding = 0) uniform samplerBuffer positions;  // [T, V] vec4
layout(binding = 1) readonly buffer Points { uint points[]; };  // [72, 6]: ids, weight bits
layout(binding = 2) readonly buffer Translation { float trans[]; };  // [T, 3]
layout(binding = 3) writeonly buffer PosedJoints { float joints[]; };  // [T, 127, 3]

layout(push_constant) uniform Push {
  uint vertex_count;
  uint point_count;
  uint first_joint;
} p;

void main() {
  uint k = gl_GlobalInvocationID.x, t = gl_GlobalInvocationID.y;
  if (k >= p.point_count) return;
  vec3 tr = vec3(trans[3u * t], trans[3u * t + 1u], trans[3u * t + 2u]);
  vec3 sum = vec3(0.0);
  for (uint q = 0u; q < 3u; ++q) {
    vec3 x = texelFetch(positions, int(t * p.vertex_count + points[6u * k + q])).xyz;
    sum += uintBitsToFloat(points[6u * k + 3u + q]) * (x - tr);
  }
  uint o = (t * 127u + p.first_joint + k) * 3u;
  vec3 j = sum + tr;
  joints[o] = j.x;
  joints[o + 1u] = j.y;
  joints[o + 2u] = j.z;
}
