#include "body/procedural_shape.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "body/joint_map.h"

namespace vkg::body::procedural {
namespace {

using Eigen::Vector3d;

constexpr double kShapePi = 3.14159265358979323846;

double shape_smoothstep(double edge0, double edge1, double x) {
  double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Rounds a profile to zero at both ends like a capsule: a quarter circle over the first and
// last `cap` of the axis.
double capsule(double s, double cap) {
  double d = std::min(s, 1 - s);
  if (d >= cap) return 1;
  double u = 1 - d / cap;
  return std::sqrt(std::max(0.0, 1 - u * u));
}

double ellipsoid(double s) {
  return std::sqrt(std::max(0.0, 1 - (2 * s - 1) * (2 * s - 1)));
}

// Piecewise smooth interpolation through (s, value) keys.
double keyed(const std::vector<std::pair<double, double>>& keys, double s) {
  if (s <= keys.front().first) return keys.front().second;
  for (size_t i = 1; i < keys.size(); ++i)
    if (s <= keys[i].first) {
      double t = shape_smoothstep(keys[i - 1].first, keys[i].first, s);
      return keys[i - 1].second + t * (keys[i].second - keys[i - 1].second);
    }
  return keys.back().second;
}

struct Section {
  double a, b;                // half-widths along n1 and n2
  double off1 = 0, off2 = 0;  // centre offset along n1 and n2
  double power = 2;           // the ring |u/a|^power + |v/b|^power = 1: 2 an ellipse, 3 a slab
};

// The point at angle phi on the ring of that power with unit half-widths (power 2: cos, sin).
std::pair<double, double> ring_point(double phi, double power) {
  const double c = std::cos(phi), s = std::sin(phi), e = 2 / power;
  return {std::copysign(std::pow(std::abs(c), e), c), std::copysign(std::pow(std::abs(s), e), s)};
}

struct TubeSpec {
  Vector3d start, end;  // the poles
  Vector3d up;          // n1 is `up` made orthogonal to the axis; n2 = axis x n1
  int rings, segments;
  double spread = 0;  // 0: rings uniform in angle (ellipsoid); 1: uniform along the axis
  std::function<Section(double)> section;
};

class Builder {
 public:
  Shape shape;

  Component& add(const TubeSpec& t, Part part, Side side = Side::Left, int finger = -1) {
    Component c;
    c.part = part;
    c.side = side;
    c.finger = finger;
    c.start = t.start;
    c.axis = (t.end - t.start).normalized();
    c.first_vertex = int(shape.vertices.size());
    c.first_face = int(shape.faces.size());
    Vector3d n1 = (t.up - t.up.dot(c.axis) * c.axis).normalized();
    Vector3d n2 = c.axis.cross(n1);
    const uint32_t base = uint32_t(shape.vertices.size());
    for (int i = 0; i < t.rings; ++i) {
      double u = double(i + 1) / (t.rings + 1);
      double s = t.spread * u + (1 - t.spread) * 0.5 * (1 - std::cos(kShapePi * u));
      Section sec = t.section(s);
      Vector3d centre = t.start + s * (t.end - t.start) + sec.off1 * n1 + sec.off2 * n2;
      for (int k = 0; k < t.segments; ++k) {
        const auto [u1, u2] = ring_point(2 * kShapePi * k / t.segments, sec.power);
        shape.vertices.push_back(centre + sec.a * u1 * n1 + sec.b * u2 * n2);
      }
    }
    Section s0 = t.section(0), s1 = t.section(1);
    c.start_pole = int(shape.vertices.size());
    shape.vertices.push_back(t.start + s0.off1 * n1 + s0.off2 * n2);
    c.end_pole = int(shape.vertices.size());
    shape.vertices.push_back(t.end + s1.off1 * n1 + s1.off2 * n2);

    // Rings turn counter-clockwise about the axis, so these windings face outwards.
    auto ring = [&](int i, int k) { return base + uint32_t(i * t.segments + (k % t.segments)); };
    for (int k = 0; k < t.segments; ++k) {
      shape.faces.push_back({uint32_t(c.start_pole), ring(0, k + 1), ring(0, k)});
      for (int i = 0; i + 1 < t.rings; ++i) {
        shape.faces.push_back({ring(i, k), ring(i, k + 1), ring(i + 1, k + 1)});
        shape.faces.push_back({ring(i, k), ring(i + 1, k + 1), ring(i + 1, k)});
      }
      shape.faces.push_back({ring(t.rings - 1, k), ring(t.rings - 1, k + 1), uint32_t(c.end_pole)});
    }
    c.vertex_count = int(shape.vertices.size()) - c.first_vertex;
    c.face_count = int(shape.faces.size()) - c.first_face;
    shape.component_of.resize(shape.vertices.size(), int(shape.components.size()));
    shape.components.push_back(c);
    return shape.components.back();
  }
};

Vector3d mirror(const Vector3d& p, Side side) {
  return side == Side::Left ? p : Vector3d(-p.x(), p.y(), p.z());
}

// Rest joints: a 1.8 m figure in the SMPL-X T-pose, arms along +-x, palms down.
std::array<Vector3d, kJoints> rest_skeleton() {
  std::array<Vector3d, kJoints> J;
  J[0] = {0, -0.36, 0.0};
  J[3] = {0, -0.24, -0.015};
  J[6] = {0, -0.10, 0.0};
  J[9] = {0, 0.02, 0.01};
  J[12] = {0, 0.22, -0.02};
  J[15] = {0, 0.30, 0.0};
  J[22] = {0, 0.33, 0.02};
  for (Side side : {Side::Left, Side::Right}) {
    int o = side == Side::Left ? 0 : 1;
    J[1 + o] = mirror({0.085, -0.45, -0.005}, side);
    J[4 + o] = mirror({0.10, -0.84, 0.0}, side);
    J[7 + o] = mirror({0.10, -1.22, -0.035}, side);
    J[10 + o] = mirror({0.11, -1.28, 0.10}, side);
    J[13 + o] = mirror({0.07, 0.14, -0.01}, side);
    J[16 + o] = mirror({0.18, 0.16, -0.02}, side);
    J[18 + o] = mirror({0.44, 0.16, -0.03}, side);
    J[20 + o] = mirror({0.70, 0.16, -0.03}, side);
    J[23 + o] = mirror({0.032, 0.395, 0.085}, side);
  }
  return J;
}

struct FingerLayout {
  Vector3d knuckle, direction;    // the first joint; the finger runs straight from it
  std::array<double, 4> lengths;  // three segments and the tip beyond the last joint
  double radius;
};

constexpr int kThumb = 4;

// Left hand, SMPL-X finger order (index, middle, pinky, ring, thumb). The fingers' first
// joints are the knuckles at the end of the palm. The thumb's first joint is its base (as
// OpenPose's hand point 1, the carpometacarpal joint): inside the palm near the wrist, on
// the front (+z) side, a little towards the palm (-y); its first segment, the metacarpal,
// runs inside the palm's edge, and it points out forward at some 35 degrees to the fingers.
std::array<FingerLayout, 5> left_fingers() {
  const Vector3d along(1, 0, 0);
  return {{{{0.795, 0.155, 0.026}, along, {0.040, 0.025, 0.020, 0.018}, 0.0088},
           {{0.798, 0.155, 0.006}, along, {0.044, 0.028, 0.022, 0.019}, 0.0093},
           {{0.785, 0.155, -0.032}, along, {0.032, 0.020, 0.017, 0.015}, 0.0080},
           {{0.793, 0.155, -0.013}, along, {0.041, 0.026, 0.020, 0.017}, 0.0085},
           {{0.714, 0.150, 0.006},
            Vector3d(0.82, -0.12, 0.56).normalized(),
            {0.042, 0.031, 0.024, 0.020},
            0.0102}}};
}

void add_hand_joints(std::array<Vector3d, kJoints>& J) {
  auto fingers = left_fingers();
  for (Side side : {Side::Left, Side::Right})
    for (int f = 0; f < 5; ++f) {
      int first = (side == Side::Left ? 25 : 40) + 3 * f;
      Vector3d p = fingers[f].knuckle;
      for (int k = 0; k < 3; ++k) {
        J[first + k] = mirror(p, side);
        p += fingers[f].lengths[k] * fingers[f].direction;
      }
    }
}

void add_torso(Builder& b) {
  // Keys along the height: half-width (x), half-depth (z), centre z.
  const std::vector<std::pair<double, double>> width = {
      {-0.52, 0.12}, {-0.42, 0.165}, {-0.26, 0.14}, {-0.10, 0.145},
      {0.04, 0.16},  {0.13, 0.175},  {0.20, 0.10},  {0.26, 0.06}};
  const std::vector<std::pair<double, double>> depth = {
      {-0.52, 0.09}, {-0.42, 0.11}, {-0.26, 0.10}, {-0.10, 0.105},
      {0.04, 0.115}, {0.13, 0.10},  {0.20, 0.07},  {0.26, 0.05}};
  const std::vector<std::pair<double, double>> front = {
      {-0.52, -0.01}, {-0.42, -0.015}, {-0.26, 0.0}, {0.04, 0.015}, {0.20, -0.01}, {0.26, -0.02}};
  const double bottom = -0.58, top = 0.28;
  TubeSpec t{{0, bottom, 0}, {0, top, 0}, {1, 0, 0}, 42, 42, 0.7, nullptr};
  t.section = [=](double s) {
    double y = bottom + s * (top - bottom);
    double e = capsule(s, 0.1);
    // n2 = y x x = -z, so a forward centre is a negative n2 offset.
    return Section{keyed(width, y) * e, keyed(depth, y) * e, 0, -keyed(front, y)};
  };
  auto& c = b.add(t, Part::Torso);
  c.chain = {
      {-1.0, 0}, {-0.24 - bottom, 3}, {-0.10 - bottom, 6}, {0.02 - bottom, 9}, {0.22 - bottom, 12}};
}

void add_head(Builder& b) {
  const Vector3d centre(0, 0.385, 0.005), radii(0.078, 0.112, 0.098);
  b.shape.head_center = centre;
  b.shape.head_radii = radii;
  TubeSpec t{centre - Vector3d(0, radii.y(), 0),
             centre + Vector3d(0, radii.y(), 0),
             {1, 0, 0},
             44,
             48,
             0.0,
             nullptr};
  t.section = [=](double s) {
    double e = ellipsoid(s);
    // A narrower chin and a fuller back of the skull.
    double chin = 1 - 0.18 * (1 - shape_smoothstep(0.0, 0.45, s));
    return Section{radii.x() * e * chin, radii.z() * e, 0, 0};
  };
  auto& c = b.add(t, Part::Head);
  c.chain = {{-1.0, 15}};
  // Nose, ears and brow ridge as smooth bumps on the ellipsoid.
  for (int v = c.first_vertex; v < c.first_vertex + c.vertex_count; ++v) {
    Vector3d& p = b.shape.vertices[v];
    Vector3d q = p - centre;
    if (q.z() > 0) {
      double nose =
          0.024 * std::exp(-std::pow(q.x() / 0.012, 2) - std::pow((q.y() + 0.012) / 0.022, 2));
      p.z() += nose;
      p.y() -= 0.25 * nose;
      p.z() += 0.006 * std::exp(-std::pow(q.x() / 0.05, 2) - std::pow((q.y() - 0.028) / 0.01, 2));
    }
    double ear =
        0.014 * std::exp(-std::pow(q.y() / 0.026, 2) - std::pow((q.z() + 0.01) / 0.016, 2));
    p.x() += q.x() > 0 ? ear : -ear;
  }
}

void add_neck_and_eyes(Builder& b, const std::array<Vector3d, kJoints>& J) {
  TubeSpec neck{{0, 0.12, -0.02}, {0, 0.37, -0.01}, {1, 0, 0}, 11, 19, 1.0, nullptr};
  neck.section = [](double s) {
    double e = capsule(s, 0.15);
    return Section{0.052 * e, 0.055 * e, 0, 0};
  };
  auto& n = b.add(neck, Part::Neck);
  n.chain = {{-1.0, 12}, {0.30 - 0.12, 15}};
  for (Side side : {Side::Left, Side::Right}) {
    const Vector3d& c = J[side == Side::Left ? 23 : 24];
    const double r = 0.012;
    TubeSpec eye{c - Vector3d(0, 0, r), c + Vector3d(0, 0, r), {0, 1, 0}, 8, 12, 0.0, nullptr};
    eye.section = [r](double s) { return Section{r * ellipsoid(s), r * ellipsoid(s)}; };
    auto& e = b.add(eye, Part::Eye, side);
    e.chain = {{-1.0, side == Side::Left ? 23 : 24}};
  }
}

// The palm: a slab with rounded edges from inside the forearm's end to just past the
// knuckles, as thick as the fingers where they leave it and as wide as the four of them, so
// that they continue its surface rather than stick out of it; its centre moves from the
// forearm's axis at the wrist to the middle of the knuckles.
void add_palm(Builder& b, Side side) {
  const double x0 = 0.682, x1 = 0.812, y = 0.155;
  // Keys along x (left hand): half-thickness (y), half-width (z) and the centre's z.
  const std::vector<std::pair<double, double>> thickness = {
      {0.682, 0.015}, {0.725, 0.0155}, {0.760, 0.0135}, {0.785, 0.0095}, {0.812, 0.009}};
  const std::vector<std::pair<double, double>> width = {
      {0.682, 0.030}, {0.705, 0.033}, {0.745, 0.0365}, {0.780, 0.038}};
  const std::vector<std::pair<double, double>> centre = {
      {0.682, -0.028}, {0.705, -0.024}, {0.755, -0.006}, {0.785, -0.0025}};
  TubeSpec palm{
      mirror({x0, y, 0}, side), mirror({x1, y, 0}, side), {0, 1, 0}, 18, 20, 0.6, nullptr};
  // n2 = axis x n1 is +z on the left and -z on the right (the axis is mirrored).
  const double z_sign = side == Side::Left ? 1 : -1;
  palm.section = [=](double s) {
    const double x = x0 + s * (x1 - x0), e = capsule(s, 0.09);
    return Section{keyed(thickness, x) * e, keyed(width, x) * e, 0, z_sign * keyed(centre, x), 3};
  };
  auto& c = b.add(palm, Part::Palm, side);
  c.chain = {{-1.0, side == Side::Left ? 20 : 21}};
}

// A finger from inside the palm to its tip: the fingers start 2 cm behind the knuckle, so
// their roots stay buried in the palm as they bend; the thumb starts just behind its base
// joint, its root thick where it fills the palm's edge (the ball of the thumb).
void add_finger(Builder& b, Side side, int f, const FingerLayout& L) {
  const double inside = f == kThumb ? 0.016 : 0.022;
  const Vector3d start = L.knuckle - inside * L.direction;
  double length = inside;
  for (double l : L.lengths) length += l;
  TubeSpec finger{mirror(start, side),
                  mirror(start + length * L.direction, side),
                  {0, 1, 0},
                  16,
                  10,
                  0.85,
                  nullptr};
  const double r = L.radius, cap = std::min(0.45, 1.2 * r / length);
  // The thumb's radius over its length: full at the ball, past the base joint (s ~ 0.12),
  // slim from the second joint (s ~ 0.44) on.
  const std::vector<std::pair<double, double>> thumb = {
      {0.0, 1.2}, {0.17, 1.6}, {0.32, 1.35}, {0.44, 1.1}, {1.0, 1.0}};
  finger.section = [=](double s) {
    double e = capsule(s, cap) * (1 - 0.2 * s) * (f == kThumb ? keyed(thumb, s) : 1.0);
    return Section{r * 0.92 * e, r * e};
  };
  auto& c = b.add(finger, Part::Finger, side, f);
  const int first = (side == Side::Left ? 25 : 40) + 3 * f;
  double at = inside;
  c.chain = {{-1.0, side == Side::Left ? 20 : 21}};
  for (int k = 0; k < 3; ++k) {
    c.chain.push_back({at, first + k});
    at += L.lengths[k];
  }
}

void add_limbs(Builder& b, Side side) {
  const int o = side == Side::Left ? 0 : 1;
  {  // Arm from inside the chest to inside the palm; n1 vertical, n2 forward or back.
    TubeSpec arm{mirror({0.06, 0.16, -0.02}, side),
                 mirror({0.725, 0.16, -0.03}, side),
                 {0, 1, 0},
                 40,
                 20,
                 0.85,
                 nullptr};
    const std::vector<std::pair<double, double>> vertical = {
        {0.0, 0.05}, {0.20, 0.056}, {0.32, 0.046}, {0.58, 0.036}, {0.70, 0.04}, {0.96, 0.024}};
    const std::vector<std::pair<double, double>> across = {
        {0.0, 0.05}, {0.20, 0.052}, {0.32, 0.047}, {0.58, 0.04}, {0.70, 0.043}, {0.96, 0.033}};
    arm.section = [=](double s) {
      double e = capsule(s, 0.06);
      return Section{keyed(vertical, s) * e, keyed(across, s) * e};
    };
    auto& c = b.add(arm, Part::Arm, side);
    double x0 = 0.06;
    c.chain = {{-1.0, 13 + o}, {0.17 - x0, 16 + o}, {0.44 - x0, 18 + o}, {0.70 - x0, 20 + o}};
  }
  add_palm(b, side);
  auto fingers = left_fingers();
  for (int f = 0; f < 5; ++f) add_finger(b, side, f, fingers[f]);
  {  // Leg from inside the hip to just below the ankle; n1 forward. 33 rings: the palms
     // have the vertices that keep the body at SMPL-X's count.
    TubeSpec leg{mirror({0.08, -0.36, -0.005}, side),
                 mirror({0.10, -1.25, -0.04}, side),
                 {0, 0, 1},
                 33,
                 24,
                 0.85,
                 nullptr};
    const std::vector<std::pair<double, double>> radius = {
        {0.0, 0.085},  {0.12, 0.088}, {0.30, 0.072}, {0.52, 0.052},
        {0.62, 0.056}, {0.72, 0.055}, {0.93, 0.036}};
    leg.section = [=](double s) {
      double e = capsule(s, 0.05);
      return Section{keyed(radius, s) * e, keyed(radius, s) * 0.95 * e};
    };
    auto& c = b.add(leg, Part::Leg, side);
    // Axis coordinate ~ distance down from y = -0.36.
    c.chain = {{-1.0, 0}, {0.05, 1 + o}, {0.48, 4 + o}, {0.86, 7 + o}};
  }
  {  // Foot from the heel to the tip of the toes, flat underneath at y = -1.30.
    const double heel_z = -0.09, toe_z = 0.17, path_y = -1.26;
    TubeSpec foot{mirror({0.10, path_y, heel_z}, side),
                  mirror({0.115, path_y, toe_z}, side),
                  {0, 1, 0},
                  18,
                  18,
                  0.8,
                  nullptr};
    const std::vector<std::pair<double, double>> height = {
        {0.0, 0.03}, {0.2, 0.04}, {0.45, 0.036}, {0.75, 0.022}, {1.0, 0.016}};
    const std::vector<std::pair<double, double>> width = {
        {0.0, 0.032}, {0.25, 0.036}, {0.7, 0.05}, {1.0, 0.044}};
    foot.section = [=](double s) {
      double e = capsule(s, 0.12);
      double a = keyed(height, s);
      return Section{a * e, keyed(width, s) * e, (-1.30 + a) - path_y, 0};
    };
    auto& c = b.add(foot, Part::Foot, side);
    c.chain = {{-1.0, 7 + o}, {0.10 - heel_z, 10 + o}};
  }
}

}  // namespace

Shape build_shape() {
  Builder b;
  b.shape.joints = rest_skeleton();
  add_hand_joints(b.shape.joints);
  add_torso(b);
  add_head(b);
  add_neck_and_eyes(b, b.shape.joints);
  add_limbs(b, Side::Left);
  add_limbs(b, Side::Right);
  if (b.shape.vertices.size() != 10475)
    throw std::logic_error("procedural body has " + std::to_string(b.shape.vertices.size()) +
                           " vertices, expected 10475");
  return std::move(b.shape);
}

}  // namespace vkg::body::procedural
