// The per-frame block mesh.vert and mesh.frag read (render/raster.cpp writes it; the C++
// mirror there is checked against this layout's 192 bytes).
struct MeshFrame {
  vec4 rotation[3];  // rows of the world -> camera rotation (w unused)
  vec4 translation;  // xyz: world -> camera translation
  vec4 intrinsics;   // fx, fy, cx, cy (OpenCV pixels: pixel centres at integers)
  vec4 viewport;     // width, height, near, far
  vec4 colour;       // material rgb
  uvec4 offsets;     // x: the frame's first vertex in the skinned vertex buffer, y: its first
                     // joint in the joint buffer, z: vertices per frame (corners past it are
                     // the floor's)
  vec4 floor_centre;  // xyz: centre of the floor square, w: half its side (0: no floor)
  vec4 floor_u;       // xyz: unit axis in the floor
  vec4 floor_v;       // xyz: the other axis; u x v points up
  vec4 floor_colour;  // rgb, display-encoded
};

// The label of floor fragments (no body part).
const uint kFloorPart = 0xffffffffu;
