#pragma once
// Geometry of the procedural body: a rest skeleton with SMPL-X joint numbering and a closed
// surface per body part (torso, neck, head, eyes, arms, palms, fingers, legs, feet), each a
// swept ellipse ("tube"; a rounded slab for the palms) whose rings follow a radius profile and
// close in two pole vertices.
// Units are metres; y up, z forward, +x the body's left (the SMPL-X frame).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "body/model.h"

namespace vkg::body::procedural {

enum class Part : uint8_t { Torso, Neck, Head, Eye, Arm, Palm, Finger, Leg, Foot };

// A joint that controls the region from its stop to the next one along a part's axis.
struct ChainStop {
  double at;  // axis coordinate where this joint's region begins
  int joint;
};

struct Component {
  Part part;
  Side side = Side::Left;        // for paired parts
  int finger = -1;               // 0..4 = index, middle, pinky, ring, thumb (SMPL-X order)
  Eigen::Vector3d start, axis;   // the axis coordinate of p is (p - start) . axis
  std::vector<ChainStop> chain;  // the joints along the axis, in order
  int first_vertex = 0, vertex_count = 0;
  int first_face = 0, face_count = 0;
  int start_pole = 0, end_pole = 0;  // vertex ids of the two poles
};

struct Shape {
  std::array<Eigen::Vector3d, kJoints> joints;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> faces;
  std::vector<Component> components;
  std::vector<int> component_of;  // per vertex
  Eigen::Vector3d head_center, head_radii;
};

// The skeleton, and a surface with exactly 10475 vertices (SMPL-X's count) in 23 closed
// components; the face count is then 2 * 10475 - 4 * 23 = 20858.
Shape build_shape();

}  // namespace vkg::body::procedural
