#version 450
#extension GL_GOOGLE_include_directive : require
// What a rasterized pixel of the body holds, by pass (specialization constant 0):
//   0 shaded: a plain material under a key, a fill and a rim light, display-encoded, alpha 1
//   1 normal: the unit camera-space normal (xyz), alpha 1
//   2 depth:  camera-space z in metres (x), alpha 1
//   3 parts:  the body-part label (x: the joint with the vertex's largest skinning weight)
// The background keeps the clear colour (alpha 0 in the conditioning passes).
#include "mesh_frame.glsl"

layout(constant_id = 0) const uint kPass = 0;

layout(std430, binding = 2) readonly buffer Frame { MeshFrame frame; };

layout(location = 0) in vec3 camera_position;
layout(location = 1) in vec3 camera_normal;
layout(location = 2) flat in uint part;
layout(location = 0) out vec4 colour;

// Lights in camera space (x right, y down, z forward), as directions towards the light.
const vec3 kKey = normalize(vec3(-0.55, -0.65, -1.0));  // upper left, in front
const vec3 kFill = normalize(vec3(0.8, -0.1, -0.6));    // right, in front
const vec3 kRim = normalize(vec3(0.2, -0.6, 1.0));      // above, behind

void main() {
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
