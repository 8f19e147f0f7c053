// The procedural hands read as hands: the fingers leave the palm flush with its surface, the
// thumb grows out of the palm's base with its first segment set in the palm, every finger's
// root is buried in the palm, and curled fingers stay joined to it.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>

#include "body/lbs.h"
#include "body/procedural_shape.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::body::procedural {
namespace {

using Eigen::Vector3d;

constexpr int kThumb = 4;
constexpr std::array<Side, 2> kSides = {Side::Left, Side::Right};

const Shape& shape() {
  static const Shape s = build_shape();
  return s;
}

const Component& component(Part part, Side side, int finger = -1) {
  for (const Component& c : shape().components)
    if (c.part == part && c.side == side && c.finger == finger) return c;
  throw std::logic_error("no such component");
}

int first_finger_joint(Side side, int finger) {
  return (side == Side::Left ? 25 : 40) + 3 * finger;
}

// Ray p + t d against triangle abc (Moller-Trumbore): t, or NaN where it misses.
double hit(const Vector3d& p, const Vector3d& d, const Vector3d& a, const Vector3d& b,
           const Vector3d& c) {
  const Vector3d e1 = b - a, e2 = c - a, q = d.cross(e2);
  const double det = e1.dot(q);
  if (std::abs(det) < 1e-15) return std::nan("");
  const Vector3d s = p - a, r = s.cross(e1);
  const double u = s.dot(q) / det, v = d.dot(r) / det;
  if (u < 0 || v < 0 || u + v > 1) return std::nan("");
  return e2.dot(r) / det;
}

// Where the line p + t d crosses the part's surface, ascending t (both directions).
std::vector<double> crossings(const std::vector<Vector3d>& v, const Component& c, const Vector3d& p,
                              const Vector3d& d) {
  std::vector<double> t;
  for (int f = c.first_face; f < c.first_face + c.face_count; ++f) {
    const auto& tri = shape().faces[f];
    const double h = hit(p, d, v[tri[0]], v[tri[1]], v[tri[2]]);
    if (!std::isnan(h)) t.push_back(h);
  }
  std::sort(t.begin(), t.end());
  return t;
}

// Inside a closed part: an odd number of crossings ahead along a direction no edge lines up with.
bool inside(const std::vector<Vector3d>& v, const Component& c, const Vector3d& p) {
  const std::vector<double> t = crossings(v, c, p, Vector3d(1, 2, 3).normalized());
  return std::count_if(t.begin(), t.end(), [](double x) { return x > 0; }) % 2 == 1;
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vector3d closest_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                             const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * vb * denom + ac * vc * denom;
}

// Distance from p to the part's surface, zero inside it.
double distance(const std::vector<Vector3d>& v, const Component& c, const Vector3d& p) {
  if (inside(v, c, p)) return 0;
  double best = 1e9;
  for (int f = c.first_face; f < c.first_face + c.face_count; ++f) {
    const auto& tri = shape().faces[f];
    best = std::min(best, (p - closest_on_triangle(p, v[tri[0]], v[tri[1]], v[tri[2]])).norm());
  }
  return best;
}

// At each knuckle the palm is no thicker than the finger leaving it (plus 3 mm), and it
// reaches no farther across the hand than the index and little fingers do: the fingers
// continue the palm instead of standing out of a wider, thicker block.
TEST(ProceduralHands, FingersLeaveThePalmFlushWithItsSurface) {
  const std::vector<Vector3d>& v = shape().vertices;
  for (Side side : kSides) {
    const Component& palm = component(Part::Palm, side);
    for (int f = 0; f < 4; ++f) {
      const Vector3d knuckle = shape().joints[first_finger_joint(side, f)];
      const Component& finger = component(Part::Finger, side, f);
      const auto p = crossings(v, palm, knuckle, Vector3d::UnitY());
      const auto q = crossings(v, finger, knuckle, Vector3d::UnitY());
      ASSERT_GE(p.size(), 2u);
      ASSERT_GE(q.size(), 2u);
      EXPECT_LT(p.back() - q.back(), 0.003) << "back of the hand, finger " << f;
      EXPECT_LT(q.front() - p.front(), 0.003) << "palm side, finger " << f;
    }
    // Index (SMPL-X finger 0) at +z, little finger (2) at -z.
    for (int f : {0, 2}) {
      const Vector3d knuckle = shape().joints[first_finger_joint(side, f)];
      const auto p = crossings(v, palm, knuckle, Vector3d::UnitZ());
      const auto q = crossings(v, component(Part::Finger, side, f), knuckle, Vector3d::UnitZ());
      ASSERT_GE(p.size(), 2u);
      ASSERT_GE(q.size(), 2u);
      const double overhang = f == 0 ? p.back() - q.back() : q.front() - p.front();
      EXPECT_LT(overhang, 0.003) << "beside finger " << f;
    }
  }
}

// The thumb's first joint is its base, inside the palm near the wrist on the thumb's side
// (+z); its first segment is set in the palm: every ring of the thumb's surface up to the
// second joint has vertices inside the palm, so no stick of thumb stands free of the hand.
TEST(ProceduralHands, ThumbGrowsFromTheBaseOfThePalm) {
  const std::vector<Vector3d>& v = shape().vertices;
  for (Side side : kSides) {
    const Component& palm = component(Part::Palm, side);
    const Component& thumb = component(Part::Finger, side, kThumb);
    const Vector3d wrist = shape().joints[side == Side::Left ? 20 : 21];
    const Vector3d base = shape().joints[first_finger_joint(side, kThumb)];
    const Vector3d second = shape().joints[first_finger_joint(side, kThumb) + 1];
    const Vector3d middle = shape().joints[first_finger_joint(side, 1)];
    EXPECT_TRUE(inside(v, palm, base));
    EXPECT_LT((base.x() - wrist.x()) / (middle.x() - wrist.x()), 1.0 / 3);
    const Vector3d index = shape().joints[first_finger_joint(side, 0)];
    const Vector3d little = shape().joints[first_finger_joint(side, 2)];
    EXPECT_LT(std::abs(base.z() - index.z()), std::abs(base.z() - little.z()));

    std::map<long long, std::vector<int>> rings;  // by axis coordinate, 1 um steps
    for (int i = thumb.first_vertex; i < thumb.first_vertex + thumb.vertex_count; ++i)
      rings[std::llround(1e6 * (v[i] - thumb.start).dot(thumb.axis))].push_back(i);
    const double second_at = (second - thumb.start).dot(thumb.axis);
    int checked = 0;
    for (const auto& [at, ring] : rings) {
      if (ring.size() < 3 || 1e-6 * double(at) > second_at) continue;
      ++checked;
      EXPECT_TRUE(
          std::any_of(ring.begin(), ring.end(), [&](int i) { return inside(v, palm, v[i]); }))
          << "thumb ring at " << 1e-6 * double(at) << " m stands free of the palm";
    }
    EXPECT_GE(checked, 3);
  }
}

// Each finger's and the thumb's root (its start and first ring) is inside the palm or within
// 3 mm of its surface.
TEST(ProceduralHands, FingerRootsAreBuriedInThePalm) {
  const std::vector<Vector3d>& v = shape().vertices;
  for (Side side : kSides) {
    const Component& palm = component(Part::Palm, side);
    for (int f = 0; f < 5; ++f) {
      const Component& finger = component(Part::Finger, side, f);
      EXPECT_TRUE(inside(v, palm, v[finger.start_pole])) << "finger " << f;
      for (int i = finger.first_vertex; i < finger.first_vertex + 10; ++i)
        EXPECT_LT(distance(v, palm, v[i]), 0.003) << "finger " << f << " vertex " << i;
    }
  }
}

// The shape's vertices posed by the model (whose file stores them in another order).
std::vector<Vector3d> posed_shape(const Model& m, const FrameParams<double>& p) {
  std::map<std::array<float, 3>, int> id;
  for (int i = 0; i < m.num_vertices; ++i)
    id[{float(m.v_template[3 * i]), float(m.v_template[3 * i + 1]),
        float(m.v_template[3 * i + 2])}] = i;
  EXPECT_EQ(int(id.size()), m.num_vertices);
  const Posed<double> posed = lbs(m, p);
  std::vector<Vector3d> out;
  for (const Vector3d& r : shape().vertices) {
    const int i = id.at({float(r.x()), float(r.y()), float(r.z())});
    out.emplace_back(posed.vertices[3 * i], posed.vertices[3 * i + 1], posed.vertices[3 * i + 2]);
  }
  return out;
}

// With the four fingers curled 1.2 rad at the knuckles, the palm's edge past the knuckles
// bends along: each of its vertices stays within 5 mm of a finger instead of jutting out
// beyond the curled fingers as a shelf (the palm held rigid leaves it 1 cm and more away).
TEST(ProceduralHands, CurledFingersStayJoinedToThePalm) {
  const Model& m = testing_support::procedural_model();
  FrameParams<double> p = FrameParams<double>::zero(m);
  for (int f = 0; f < 4; ++f) {
    p.left_hand[9 * f + 2] = -1.2;  // flexion: about -z on the left, +z on the right
    p.right_hand[9 * f + 2] = 1.2;
  }
  const std::vector<Vector3d> posed = posed_shape(m, p);
  const std::vector<Vector3d>& rest = shape().vertices;
  for (Side side : kSides) {
    const Component& palm = component(Part::Palm, side);
    for (int i = palm.first_vertex; i < palm.first_vertex + palm.vertex_count; ++i) {
      // Past the knuckle of the finger nearest across the hand.
      int f_near = 0;
      for (int f = 1; f < 4; ++f)
        if (std::abs(rest[i].z() - shape().joints[first_finger_joint(side, f)].z()) <
            std::abs(rest[i].z() - shape().joints[first_finger_joint(side, f_near)].z()))
          f_near = f;
      if (std::abs(rest[i].x()) <
          std::abs(shape().joints[first_finger_joint(side, f_near)].x()) + 0.005)
        continue;
      double nearest = 1e9;
      for (int f = 0; f < 4; ++f)
        nearest = std::min(nearest, distance(posed, component(Part::Finger, side, f), posed[i]));
      EXPECT_LT(nearest, 0.005) << "palm vertex " << i << " at rest x " << rest[i].x();
    }
  }
}

}  // namespace
}  // namespace vkg::body::procedural
