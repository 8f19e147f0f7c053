#version 450
#extension GL_GOOGLE_include_directive : require
// What a rasterized pixel of the body holds, by pass (specialization constant 0):
//   0 shaded: a plain material under a key, a fill and a rim light, display-encoded, alpha 1
//   1 normal: the unit camera-space normal (xyz), alpha 1
//   2 depth:  camera-space z in metres (x), alpha 1
//   3 parts:  the body-part label (x: the joint with the vertex's largest skinning weight)
// The background keeps the clear colour (alpha 0 in the conditioning passes). The optional
// floor is drawn in the shaded pass only: its colour darkened by a soft contact shadow, a
// sum of blobs under the joints near it that widen and fade with their height.
#include "mesh_frame.glsl"

layout(constant_id = 0) const uint kPass = 0;
// Whether the draw holds the floor's triangles (specialization constant 1). Without a floor
// its shading is compiled out: a CPU driver runs a branch under a mask of its pixels even
// when none takes it, which cost every body pixel the shadow's 13 joint reads and 26
// exponentials (about half of lavapipe's CPU time for a speaker filling the frame).
layout(constant_id = 1) const bool kFloor = false;

layout(std430, binding = 2) readonly buffer Frame { MeshFrame frame; };
layout(std430, binding = 3) readonly buffer Joints { float joints[]; };

layout(location = 0) in vec3 camera_position;
layout(location = 1) in vec3 camera_normal;
layout(location = 2) flat in uint part;
layout(location = 3) in vec3 world_position;
layout(location = 0) out vec4 colour;

// Lights in camera space (x right, y down, z forward), as directions towards the light.
const vec3 kKey = normalize(vec3(-0.55, -0.65, -1.0));  // upper left, in front
const vec3 kFill = normalize(vec3(0.8, -0.1, -0.6));    // right, in front
const vec3 kRim = normalize(vec3(0.2, -0.6, 1.0));      // above, behind

// Pelvis, knees, ankles, feet, big/small toes and heels (SMPL-X joints).
const uint kShadowJoints[13] = uint[](0u, 4u, 5u, 7u, 8u, 10u, 11u, 60u, 61u, 62u, 63u, 64u, 65u);

vec4 floor_colour() {
  vec3 up = normalize(cross(frame.floor_u.xyz, frame.floor_v.xyz));
  float light = 1.0;
  for (int i = 0; i < 13; ++i) {
    uint at = (frame.offsets.y + kShadowJoints[i]) * 3u;
    vec3 q = vec3(joints[at], joints[at + 1u], joints[at + 2u]);
    float height = max(dot(q - frame.floor_centre.xyz, up), 0.0);
    vec3 d = world_position - q;
    d -= dot(d, up) * up;
    float radius = 0.08 + 0.4 * height;
    light *= 1.0 - 0.6 * exp(-dot(d, d) / (radius * radius)) * exp(-height / 0.5);
  }
  vec3 base = frame.floor_colour.rgb;
  return vec4(sqrt(base * base * light), 1.0);
}

void main() {
  if (kFloor && part == kFloorPart) {
    if (kPass != 0u) discard;  // the conditioning maps show the body only
    colour = floor_colour();
    return;
  }
  vec3 n = normalize(camera_normal);
  if (kPass == 1u) {
    colour = vec4(n, 1.0);
  } else if (kPass == 2u) {
    colour = vec4(camera_position.z, 0.0, 0.0, 1.0);
  } else if (kPass == 3u) {
    colour = vec4(float(part), 0.0, 0.0, 1.0);
  } else {
    vec3 to_eye = normalize(-camera_position);
    if (dot(n, to_eye) < 0.0) n = -n;  // interpolated normals can tip over at silhouettes
    float key = max(dot(n, kKey), 0.0);
    float fill = max(dot(n, kFill), 0.0);
    // Powers by multiplication and a square-root display encoding (gamma 2): pow() is an
    // exp/log pair per call on a CPU driver, and this shader runs for every covered pixel.
    float edge = 1.0 - max(dot(n, to_eye), 0.0);
    float rim = edge * edge * edge * (0.5 + 0.5 * max(dot(n, kRim), 0.0));
    float s = max(dot(n, normalize(kKey + to_eye)), 0.0);
    s *= s;
    s *= s;
    s *= s;
    s *= s;
    s *= s;  // s^32
    vec3 base = frame.colour.rgb * frame.colour.rgb;  // display-encoded colour to linear
    vec3 linear = base * (0.12 + 0.85 * key + 0.3 * fill) + vec3(0.35 * rim + 0.15 * s);
    colour = vec4(sqrt(clamp(linear, 0.0, 1.0)), 1.0);
  }
}
