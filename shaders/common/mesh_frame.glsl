// The per-frame block mesh.vert and mesh.frag read (render/raster.cpp writes it; the C++
// mirror there is checked against this layout's 128 bytes).
struct MeshFrame {
  vec4 rotation[3];  // rows of the world -> camera rotation (w unused)
  vec4 translation;  // xyz: world -> camera translation
  vec4 intrinsics;   // fx, fy, cx, cy (OpenCV pixels: pixel centres at integers)
  vec4 viewport;     // width, height, near, far
  vec4 colour;       // material rgb
  uvec4 offsets;     // x: the frame's first vertex in the skinned vertex buffer
};
