#pragma once
// Per-vertex normals of a triangle mesh: the normalised sum of the area-weighted normals
// (b - a) x (c - a) of the faces around each vertex; zero for a vertex no face uses. The
// CPU reference of the GPU normals (shaders/skin_normals.comp).
#include <cmath>
#include <cstdint>
#include <vector>

namespace vkg::body {

template <typename T>
std::vector<T> vertex_normals(const std::vector<T>& vertices, const std::vector<uint32_t>& faces) {
  std::vector<T> n(vertices.size(), T(0));
  for (size_t f = 0; f + 2 < faces.size(); f += 3) {
    const T* a = &vertices[3 * size_t(faces[f])];
    const T* b = &vertices[3 * size_t(faces[f + 1])];
    const T* c = &vertices[3 * size_t(faces[f + 2])];
    T e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    T e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    T cross[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                  e1[0] * e2[1] - e1[1] * e2[0]};
    for (int k = 0; k < 3; ++k)
      for (int c3 = 0; c3 < 3; ++c3) n[3 * size_t(faces[f + k]) + c3] += cross[c3];
  }
  for (size_t v = 0; v < n.size(); v += 3) {
    T len = std::sqrt(n[v] * n[v] + n[v + 1] * n[v + 1] + n[v + 2] * n[v + 2]);
    for (int c = 0; c < 3; ++c) n[v + c] = len > T(0) ? n[v + c] / len : T(0);
  }
  return n;
}

}  // namespace vkg::body
