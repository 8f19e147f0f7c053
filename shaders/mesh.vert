#version 450
#extension GL_GOOGLE_include_directive : require
// Pulls each triangle corner of the skinned mesh from the GPU skinning's output (float32
// [frames, V, 6]: position, unit normal) and projects it with an OpenCV pinhole camera.
// The draw is indexed by the face list, so gl_VertexIndex is the mesh vertex (and the
// driver's vertex cache shades each vertex about once instead of once per corner).
// Indices past the mesh's vertices are the four corners of the optional floor square.
#include "mesh_frame.glsl"

layout(std430, binding = 0) readonly buffer Vertices { float vertices[]; };
layout(std430, binding = 1) readonly buffer Parts { uint parts[]; };
layout(std430, binding = 2) readonly buffer Frame { MeshFrame frame; };

layout(location = 0) out vec3 camera_position;
layout(location = 1) out vec3 camera_normal;
layout(location = 2) flat out uint part;
layout(location = 3) out vec3 world_position;

void main() {
  uint v = gl_VertexIndex;
  vec3 p, n;
  if (v >= frame.offsets.z) {
    uint c = v - frame.offsets.z;  // 0..3 counter-clockwise seen from above
    vec2 s = vec2(c == 1u || c == 2u ? 1.0 : -1.0, c >= 2u ? 1.0 : -1.0) * frame.floor_centre.w;
    p = frame.floor_centre.xyz + s.x * frame.floor_u.xyz + s.y * frame.floor_v.xyz;
    n = cross(frame.floor_u.xyz, frame.floor_v.xyz);
    part = kFloorPart;
  } else {
    uint at = (frame.offsets.x + v) * 6u;
    p = vec3(vertices[at], vertices[at + 1u], vertices[at + 2u]);
    n = vec3(vertices[at + 3u], vertices[at + 4u], vertices[at + 5u]);
    part = parts[v];
  }
  world_position = p;
  vec3 q = vec3(dot(frame.rotation[0].xyz, p), dot(frame.rotation[1].xyz, p),
                dot(frame.rotation[2].xyz, p)) + frame.translation.xyz;
  camera_position = q;
  camera_normal = vec3(dot(frame.rotation[0].xyz, n), dot(frame.rotation[1].xyz, n),
                       dot(frame.rotation[2].xyz, n));
  // Pixel u (OpenCV) sits at framebuffer x = u + 0.5, so ndc = 2 (u + 0.5) / width - 1; all
  // of it times z, the clip w. Depth maps [near, far] to [0, 1].
  vec4 k = frame.intrinsics;
  float w = frame.viewport.x, h = frame.viewport.y, near = frame.viewport.z, far = frame.viewport.w;
  float z = q.z;
  gl_Position = vec4(2.0 * (k.x * q.x + (k.z + 0.5) * z) / w - z,
                     2.0 * (k.y * q.y + (k.w + 0.5) * z) / h - z,
                     (z - near) * far / (far - near), z);
}
