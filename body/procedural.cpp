#include "body/procedural.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include "body/joint_map.h"
#include "body/model.h"
#include "body/procedural_shape.h"

namespace vkg::body {
namespace {

using Eigen::Vector3d;
using procedural::Component;
using procedural::Part;
using procedural::Shape;

constexpr int V = 10475;
constexpr int kBodyShapes = 10, kExpressions = 10;
constexpr double kPi = 3.14159265358979323846;

double smoothstep(double edge0, double edge1, double x) {
  double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// A Gaussian bump cut to exactly zero far out, so that the bases compress well.
double bump(double distance, double sigma) {
  double g = std::exp(-0.5 * (distance / sigma) * (distance / sigma));
  return g < 1e-4 ? 0.0 : g;
}

// Portable random numbers: std distributions differ between standard libraries.
class Random {
 public:
  explicit Random(uint32_t seed) : engine_(seed) {}
  double uniform() { return (double(engine_()) + 0.5) / 4294967296.0; }
  double normal() {
    double u = uniform(), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * kPi * v);
  }
  Vector3d unit() { return Vector3d(normal(), normal(), normal()).normalized(); }

 private:
  std::mt19937 engine_;
};

int find_component(const Shape& s, Part part, Side side = Side::Left, int finger = -1) {
  for (size_t i = 0; i < s.components.size(); ++i) {
    const Component& c = s.components[i];
    bool paired = part != Part::Torso && part != Part::Neck && part != Part::Head;
    if (c.part == part && (!paired || c.side == side) && c.finger == finger) return int(i);
  }
  throw std::logic_error("procedural body: missing component");
}

// ---- skinning weights ------------------------------------------------------------------

double blend_width(Part part) {
  switch (part) {
    case Part::Torso:
      return 0.04;
    case Part::Neck:
      return 0.03;
    case Part::Arm:
      return 0.035;
    case Part::Leg:
      return 0.05;
    case Part::Foot:
      return 0.025;
    case Part::Finger:
      return 0.005;
    default:
      return 0.01;
  }
}

// Each joint owns its stretch of the part's axis; across each stop the weight passes from
// one joint to the next with a smoothstep, so the weights sum to one and vary smoothly.
void chain_weights(const Component& c, const Vector3d& p, double* w) {
  const double u = (p - c.start).dot(c.axis), width = blend_width(c.part);
  double entering = 1.0;
  for (size_t k = 0; k < c.chain.size(); ++k) {
    double next = k + 1 < c.chain.size()
                      ? smoothstep(c.chain[k + 1].at - width, c.chain[k + 1].at + width, u)
                      : 0.0;
    w[c.chain[k].joint] += entering - next;
    entering = next;
  }
}

void blend_towards(double* w, double amount, const std::vector<std::pair<int, double>>& target) {
  if (amount <= 0) return;
  for (int j = 0; j < kJoints; ++j) w[j] *= 1 - amount;
  for (auto [joint, weight] : target) w[joint] += amount * weight;
}

// The palm's edge past the knuckles bends with the fingers (at its end nine tenths as far),
// as the skin between them does, so that a curled finger stays joined to the palm instead of
// leaving the palm's end jutting out as a shelf: towards the first joints of the two fingers
// either side of the vertex (across the hand, z), from 1 cm before the knuckles to 1.2 cm
// past them.
void knuckle_weights(const Shape& s, const Vector3d& p, int side, double* w) {
  // Index, middle, ring, pinky: SMPL-X fingers 0, 1, 3, 2, in decreasing z.
  const int first = side == 0 ? 25 : 40;
  const std::array<int, 4> joint = {first, first + 3, first + 9, first + 6};
  int k = 0;
  while (k + 2 < 4 && p.z() < s.joints[joint[k + 1]].z()) ++k;
  const Vector3d &a = s.joints[joint[k]], &b = s.joints[joint[k + 1]];
  const double t = std::clamp((p.z() - a.z()) / (b.z() - a.z()), 0.0, 1.0);
  const double knuckle = std::abs(a.x() + t * (b.x() - a.x()));
  blend_towards(w, 0.9 * smoothstep(knuckle - 0.010, knuckle + 0.012, std::abs(p.x())),
                {{joint[k], 1 - t}, {joint[k + 1], t}});
}

std::vector<double> skinning_weights(const Shape& s) {
  std::vector<double> weights(size_t(V) * kJoints, 0.0);
  for (int v = 0; v < V; ++v) {
    const Component& c = s.components[s.component_of[v]];
    const Vector3d& p = s.vertices[v];
    double* w = weights.data() + size_t(v) * kJoints;
    chain_weights(c, p, w);
    const int o = p.x() > 0 ? 0 : 1;  // left or right joint of a pair
    const double ax = std::abs(p.x());
    if (c.part == Part::Torso) {
      // The hips follow the thighs; the top corners follow the collars and shoulders.
      blend_towards(w, smoothstep(-0.37, -0.47, p.y()) * smoothstep(0.03, 0.10, ax),
                    {{1 + o, 1.0}});
      double q = smoothstep(0.13, 0.19, ax);
      blend_towards(w, smoothstep(0.05, 0.13, p.y()) * smoothstep(0.05, 0.13, ax),
                    {{13 + o, 1 - q}, {16 + o, q}});
    } else if (c.part == Part::Palm) {
      knuckle_weights(s, p, o, w);
    } else if (c.part == Part::Head) {
      blend_towards(
          w, smoothstep(0.345, 0.31, p.y()) * smoothstep(-0.02, 0.03, p.z() - s.head_center.z()),
          {{22, 1.0}});
    }
    for (int j = 0; j < kJoints; ++j)
      if (w[j] < 1e-6) w[j] = 0;
    double total = std::accumulate(w, w + kJoints, 0.0);
    for (int j = 0; j < kJoints; ++j) w[j] /= total;
  }
  return weights;
}

// ---- joint regressor -------------------------------------------------------------------

int host_component(const Shape& s, int j) {
  const Side side =
      std::string_view(kSmplxJointNames[j]).starts_with("right") ? Side::Right : Side::Left;
  switch (j) {
    case 0:
    case 3:
    case 6:
    case 9:
      return find_component(s, Part::Torso);
    case 1:
    case 2:
    case 4:
    case 5:
    case 7:
    case 8:
      return find_component(s, Part::Leg, side);
    case 10:
    case 11:
      return find_component(s, Part::Foot, side);
    case 12:
    case 15:
      return find_component(s, Part::Neck);
    case 22:
      return find_component(s, Part::Head);
    case 23:
    case 24:
      return find_component(s, Part::Eye, side);
    default:
      break;
  }
  if (j < 25) return find_component(s, Part::Arm, side);  // collars, shoulders, elbows, wrists
  return find_component(s, Part::Finger, side, ((j - 25) % 15) / 3);
}

// Each joint is the minimum-norm affine combination of the host part's vertices nearest
// to it, so J_regressor * v_template gives the rest joints exactly.
std::vector<double> joint_regressor(const Shape& s) {
  std::vector<double> reg(size_t(kJoints) * V, 0.0);
  for (int j = 0; j < kJoints; ++j) {
    const Component& c = s.components[host_component(s, j)];
    const Vector3d& p = s.joints[j];
    std::vector<std::pair<double, int>> near;
    for (int v = c.first_vertex; v < c.first_vertex + c.vertex_count; ++v)
      near.push_back({(s.vertices[v] - p).norm(), v});
    std::sort(near.begin(), near.end());
    size_t count = 0;
    while (count < near.size() && (count < 16 || near[count].first <= 1.5 * near[0].first)) ++count;
    Eigen::MatrixXd A(4, count);
    for (size_t k = 0; k < count; ++k) {
      A.block<3, 1>(0, k) = s.vertices[near[k].second];
      A(3, k) = 1;
    }
    Eigen::Vector4d b(p.x(), p.y(), p.z(), 1);
    Eigen::VectorXd w = A.completeOrthogonalDecomposition().solve(b);
    if ((A * w - b).norm() > 1e-10)
      throw std::logic_error("procedural body: joint " + std::to_string(j) + " not reproducible");
    for (size_t k = 0; k < count; ++k) reg[size_t(j) * V + near[k].second] = w[k];
  }
  return reg;
}

// ---- blend shapes ----------------------------------------------------------------------

// A smooth random displacement field: one plane wave of 4..8 rad/m per axis.
struct SineField {
  std::array<Vector3d, 3> wave;
  std::array<double, 3> phase;
  double amplitude;
  SineField(Random& random, double amplitude_) : amplitude(amplitude_) {
    for (int c = 0; c < 3; ++c) {
      wave[c] = random.unit() * (4 + 4 * random.uniform());
      phase[c] = 2 * kPi * random.uniform();
    }
  }
  Vector3d operator()(const Vector3d& p) const {
    Vector3d out;
    for (int c = 0; c < 3; ++c) out[c] = amplitude * std::sin(wave[c].dot(p) + phase[c]);
    return out;
  }
};

// shapedirs as (V*3) x 20: 10 smooth whole-body fields, then 10 fields local to the face.
std::vector<double> shape_bases(const Shape& s, uint32_t seed) {
  const int L = kBodyShapes + kExpressions;
  std::vector<double> dirs(size_t(V) * 3 * L, 0.0);
  const Vector3d pelvis = s.joints[0], head = s.head_center;
  const double face_z = head.z() + s.head_radii.z();
  Random random(seed * 7919u + 1);
  const SineField body_field(random, 0.01);
  std::vector<SineField> face_fields;
  for (int l = 15; l < L; ++l) face_fields.emplace_back(random, 0.004);
  for (int v = 0; v < V; ++v) {
    const Vector3d& p = s.vertices[v];
    const Component& c = s.components[s.component_of[v]];
    std::array<Vector3d, kBodyShapes + kExpressions> f;
    f.fill(Vector3d::Zero());
    f[0] = 0.04 * (p - pelvis);
    f[1] = {0.06 * p.x(), 0, 0};
    f[2] = {0, 0, 0.08 * p.z()};
    double below = p.y() - pelvis.y();
    f[3] = {0, -0.06 * 0.05 * std::log1p(std::exp(-below / 0.05)), 0};
    f[4] = {0, 0, 0.025 * bump((p - Vector3d(0, -0.17, 0.09)).norm(), 0.09)};
    f[5] = {0.2 * p.x() * bump(p.y() - 0.15, 0.07), 0, 0};
    f[6] = {0.2 * p.x() * bump(p.y() + 0.45, 0.08), 0, 0};
    f[7] = 0.06 * (p - head) * bump((p - head).norm(), 0.12);
    double arm =
        smoothstep(0.18, 0.26, std::abs(p.x())) * (1 - smoothstep(0.62, 0.70, std::abs(p.x())));
    f[8] = arm * Vector3d(0, 0.06 * (p.y() - 0.16), 0.06 * (p.z() + 0.03));
    f[9] = body_field(p);
    if (c.part == Part::Head) {
      const double sx = p.x() > 0 ? 1 : -1;
      f[10] =
          Vector3d(0, -0.012, 0.002) * bump((p - Vector3d(0, 0.315, face_z - 0.01)).norm(), 0.025);
      f[11] = Vector3d(0.004 * sx, 0.005, 0) *
              bump((p - Vector3d(0.025 * sx, 0.335, face_z - 0.015)).norm(), 0.012);
      f[12] = Vector3d(0, 0.006, 0) * bump(std::hypot(p.x() / 3, p.y() - 0.418), 0.012) *
              smoothstep(head.z(), face_z, p.z());
      f[13] = Vector3d(0, 0, 0.007) * bump((p - Vector3d(0, 0.335, face_z - 0.005)).norm(), 0.015);
      f[14] = Vector3d(0.005 * sx, 0, 0.004) *
              bump((p - Vector3d(0.045 * sx, 0.35, face_z - 0.03)).norm(), 0.02);
      double face = bump((p - Vector3d(0, 0.36, face_z - 0.01)).norm(), 0.05) *
                    smoothstep(head.z(), face_z - 0.04, p.z());
      for (int l = 15; l < L; ++l) f[l] = face * face_fields[l - 15](p);
    }
    for (int c3 = 0; c3 < 3; ++c3)
      for (int l = 0; l < L; ++l) dirs[(size_t(v) * 3 + c3) * L + l] = f[l][c3];
  }
  return dirs;
}

// posedirs as (V*3) x 486: a smooth bulge around each joint, one random direction per
// entry of that joint's (R - I), on the vertices the joint or its parent moves. Written in
// float32, straight into the final vertex order (`where`) of the array's bytes: it is 61 MB,
// and each copy of it costs a tenth of a second of page faults.
io::Array pose_bases(const Shape& s, const std::vector<double>& weights,
                     const std::vector<int>& where, uint32_t seed) {
  io::Array dirs;
  dirs.dtype = "<f4";
  dirs.shape = {size_t(V), 3, size_t(kPoseFeatures)};
  dirs.data.assign(dirs.size() * sizeof(float), '\0');  // 0.0f is all zero bytes
  char* bytes = dirs.data.data();
  Random random(seed * 31337u + 3);
  for (int j = 1; j < kJoints; ++j) {
    double sigma = 0.06, amplitude = 0.004;
    if (j == 22) sigma = 0.02, amplitude = 0.002;
    if (j == 23 || j == 24) amplitude = 0;  // the eyes turn rigidly
    if (j >= 25) sigma = 0.01, amplitude = 0.0015;
    std::array<Vector3d, 9> direction;
    for (auto& d : direction) d = random.unit();
    const int parent = kSmplxParents[j];
    for (int v = 0; v < V; ++v) {
      const double* w = weights.data() + size_t(v) * kJoints;
      if (w[j] == 0 && w[parent] == 0) continue;
      double g = amplitude * bump((s.vertices[v] - s.joints[j]).norm(), sigma);
      if (g == 0) continue;
      for (int e = 0; e < 9; ++e)
        for (int c = 0; c < 3; ++c) {
          const float value = float(g * direction[e][c]);
          const size_t at = (size_t(where[v]) * 3 + c) * kPoseFeatures + 9 * (j - 1) + e;
          std::memcpy(bytes + at * sizeof(float), &value, sizeof(float));
        }
    }
  }
  return dirs;
}

// ---- hands -----------------------------------------------------------------------------

// Flexion of each finger joint of the left hand (fingers along +x, palm down: curling
// towards -y is a rotation about -z); the thumb curls across the palm.
std::array<double, kHandPose> left_curl() {
  std::array<double, kHandPose> curl{};
  for (int k = 0; k < 15; ++k) {
    bool thumb = k >= 12;
    curl[3 * k + 0] = 0;
    curl[3 * k + 1] = thumb ? -0.5 : 0;
    curl[3 * k + 2] = thumb ? -0.5 : -1;
  }
  return curl;
}

// The right hand mirrors the left: an axis-angle vector maps as (x, -y, -z) under x -> -x.
std::vector<double> mirror_hand(const std::vector<double>& left, size_t rows) {
  std::vector<double> right(left);
  for (size_t r = 0; r < rows; ++r)
    for (int k = 0; k < 15; ++k)
      for (int c = 1; c < 3; ++c) right[r * kHandPose + 3 * k + c] *= -1;
  return right;
}

void hand_bases(uint32_t seed, std::vector<double> components[2], std::vector<double> mean[2]) {
  Random random(seed * 65537u + 4);
  auto curl = left_curl();
  Eigen::MatrixXd M(kHandPose, kHandPose);
  for (int i = 0; i < kHandPose; ++i) M(i, 0) = curl[i];
  for (int k = 1; k < kHandPose; ++k)
    for (int i = 0; i < kHandPose; ++i) M(i, k) = random.normal();
  Eigen::MatrixXd Q = M.householderQr().householderQ();
  if (Q.col(0).dot(M.col(0)) < 0) Q.col(0) *= -1;  // component 0 curls the fingers
  components[0].resize(kHandPose * kHandPose);
  for (int k = 0; k < kHandPose; ++k)
    for (int i = 0; i < kHandPose; ++i) components[0][k * kHandPose + i] = Q(i, k);
  components[1] = mirror_hand(components[0], kHandPose);
  mean[0].resize(kHandPose);
  for (int i = 0; i < kHandPose; ++i) mean[0][i] = 0.2 * curl[i];
  mean[1] = mirror_hand(mean[0], 1);
}

// ---- face landmarks and vertex joints --------------------------------------------------

// The 51 static landmarks (OpenPose face points 17..67) as (x, y) on the face, seen from
// the front: brows, nose bridge, nostrils, eyes, outer and inner lips.
std::vector<std::pair<double, double>> landmark_targets() {
  // OpenPose orders each group by increasing image x, i.e. increasing body x seen from
  // the front: the subject's right (-x) comes first.
  std::vector<std::pair<double, double>> t;
  for (double first : {-0.055, 0.013})
    for (int k = 0; k < 5; ++k) {
      double x = first + 0.0105 * k, u = (std::abs(x) - 0.033) / 0.022;
      t.push_back({x, 0.418 + 0.006 * (1 - u * u)});
    }
  for (int k = 0; k < 4; ++k) t.push_back({0.0, 0.405 - 0.011 * k});
  for (int k = 0; k < 5; ++k) t.push_back({-0.016 + 0.008 * k, 0.362 - (k == 2 ? 0.002 : 0.0)});
  // Each eye: left corner, two upper points, right corner, two lower points.
  const double dx[6] = {-0.012, -0.005, 0.005, 0.012, 0.005, -0.005};
  const double dy[6] = {0, 0.004, 0.004, 0, -0.004, -0.004};
  for (double cx : {-0.032, 0.032})
    for (int k = 0; k < 6; ++k) t.push_back({cx + dx[k], 0.395 + dy[k]});
  // Lips from the right corner over the upper lip and back along the lower lip.
  for (auto [count, half_width, half_height] : {std::tuple{12, 0.025, 0.011}, {8, 0.018, 0.004}})
    for (int k = 0; k < count; ++k) {
      double a = kPi - 2 * kPi * k / count;
      t.push_back({half_width * std::cos(a), 0.335 + half_height * std::sin(a)});
    }
  return t;
}

// Casts (x, y) along -z onto the head, whose vertices are given (possibly turned): the
// front-most triangle hit and the point's barycentric weights in it; -1 when none is hit.
int cast_onto_head(const Shape& s, const std::vector<Vector3d>& vertices, double x, double y,
                   std::array<double, 3>& weights) {
  const Component& head = s.components[find_component(s, Part::Head)];
  double best_z = -1e9;
  int best = -1;
  for (int f = head.first_face; f < head.first_face + head.face_count; ++f) {
    const auto& tri = s.faces[f];
    const Vector3d &a = vertices[tri[0]], &b = vertices[tri[1]], &c = vertices[tri[2]];
    double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (det <= 1e-14) continue;  // seen from the back or edge-on
    double wb = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
    double wc = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
    double wa = 1 - wb - wc;
    if (wa < 0 || wb < 0 || wc < 0) continue;
    double z = wa * a.z() + wb * b.z() + wc * c.z();
    if (z > best_z) best_z = z, best = f, weights = {wa, wb, wc};
  }
  return best;
}

void face_landmarks(const Shape& s, std::vector<int64_t>& faces, std::vector<double>& bary) {
  for (auto [x, y] : landmark_targets()) {
    std::array<double, 3> w{};
    int face = cast_onto_head(s, s.vertices, x, y, w);
    if (face < 0) throw std::logic_error("procedural body: a face landmark misses the head");
    faces.push_back(face);
    bary.insert(bary.end(), w.begin(), w.end());
  }
}

// The 17 face-contour landmarks (OpenPose face points 0..16, right ear over the chin to the
// left ear) for each of 79 head turns, as smplx's use_face_contour reads them: row b is the
// contour seen with the head turned about y by -b degrees (b <= 39) or by b - 39 degrees
// (b >= 40). Each contour follows the turned head's silhouette below eye level, pulled in
// slightly so that every point falls on a triangle seen from the front.
void contour_landmarks(const Shape& s, std::vector<int64_t>& faces, std::vector<double>& bary) {
  constexpr int kTurns = 79, kContour = 17;
  constexpr double kEyeLevel = 0.395, kInset = 0.85, kBand = 0.006;
  const Component& head = s.components[find_component(s, Part::Head)];
  const int first = head.first_vertex, last = head.first_vertex + head.vertex_count;
  const Vector3d pivot = s.joints[15];  // the head joint
  std::vector<Vector3d> turned(s.vertices.size());
  for (int b = 0; b < kTurns; ++b) {
    double degrees = b <= 39 ? -b : b - 39;
    Eigen::Matrix3d R =
        Eigen::AngleAxisd(degrees * kPi / 180, Vector3d::UnitY()).toRotationMatrix();
    double lowest = 1e9;
    for (int v = first; v < last; ++v) {
      turned[v] = pivot + R * (s.vertices[v] - pivot);
      lowest = std::min(lowest, turned[v].y());
    }
    for (int k = 0; k < kContour; ++k) {
      double angle = kPi * k / (kContour - 1);
      double y = kEyeLevel - kInset * (kEyeLevel - lowest) * std::sin(angle);
      double lo_x = 1e9, hi_x = -1e9;  // the silhouette's extent at this height
      for (int v = first; v < last; ++v)
        if (std::abs(turned[v].y() - y) < kBand) {
          lo_x = std::min(lo_x, turned[v].x());
          hi_x = std::max(hi_x, turned[v].x());
        }
      double x = (lo_x + hi_x) / 2 - kInset * (hi_x - lo_x) / 2 * std::cos(angle);
      std::array<double, 3> w{};
      int face = cast_onto_head(s, turned, x, y, w);
      if (lo_x > hi_x || face < 0)
        throw std::logic_error("procedural body: a contour landmark misses the head");
      faces.push_back(face);
      bary.insert(bary.end(), w.begin(), w.end());
    }
  }
}

int nearest_vertex(const Shape& s, const Component& c, const Vector3d& target) {
  int best = c.first_vertex;
  for (int v = c.first_vertex; v < c.first_vertex + c.vertex_count; ++v)
    if ((s.vertices[v] - target).norm() < (s.vertices[best] - target).norm()) best = v;
  return best;
}

// The vertex of this mesh that plays each SMPL-X vertex joint (joint_map.h order).
std::array<int, kVertexJoints> vertex_joint_sources(const Shape& s) {
  const Component& head = s.components[find_component(s, Part::Head)];
  std::array<int, kVertexJoints> src{};
  int nose = head.first_vertex, left_ear = nose, right_ear = nose;
  for (int v = head.first_vertex; v < head.first_vertex + head.vertex_count; ++v) {
    if (s.vertices[v].z() > s.vertices[nose].z()) nose = v;
    if (s.vertices[v].x() > s.vertices[left_ear].x()) left_ear = v;
    if (s.vertices[v].x() < s.vertices[right_ear].x()) right_ear = v;
  }
  src[0] = nose;
  src[1] = s.components[find_component(s, Part::Eye, Side::Right)].end_pole;
  src[2] = s.components[find_component(s, Part::Eye, Side::Left)].end_pole;
  src[3] = right_ear;
  src[4] = left_ear;
  for (Side side : {Side::Left, Side::Right}) {
    const double sx = side == Side::Left ? 1 : -1;
    const Component& foot = s.components[find_component(s, Part::Foot, side)];
    int at = side == Side::Left ? 5 : 8;
    src[at + 0] = nearest_vertex(s, foot, {sx * 0.09, -1.285, 0.165});  // big toe
    src[at + 1] = nearest_vertex(s, foot, {sx * 0.15, -1.285, 0.125});  // small toe
    src[at + 2] = nearest_vertex(s, foot, {sx * 0.10, -1.30, -0.085});  // heel
    // Fingertips thumb, index, middle, ring, pinky; SMPL-X finger order is index, middle,
    // pinky, ring, thumb.
    const int finger_of_tip[5] = {4, 0, 1, 3, 2};
    for (int k = 0; k < 5; ++k)
      src[(side == Side::Left ? 11 : 16) + k] =
          s.components[find_component(s, Part::Finger, side, finger_of_tip[k])].end_pole;
  }
  return src;
}

// new id -> old id, putting each vertex joint's vertex at its SMPL-X id.
std::vector<int> vertex_order(const std::array<int, kVertexJoints>& sources) {
  std::vector<int> order(V), where(V);
  std::iota(order.begin(), order.end(), 0);
  std::iota(where.begin(), where.end(), 0);
  for (int k = 0; k < kVertexJoints; ++k) {
    int from = where[sources[k]], to = kVertexJointIds[k];
    std::swap(order[from], order[to]);
    where[order[from]] = from;
    where[order[to]] = to;
  }
  return order;
}

}  // namespace

std::vector<double> procedural_rest_joints() {
  Shape s = procedural::build_shape();
  std::vector<double> out;
  for (const Vector3d& j : s.joints) out.insert(out.end(), {j.x(), j.y(), j.z()});
  return out;
}

NpzMembers procedural_model_arrays(uint32_t seed) {
  Shape s = procedural::build_shape();
  std::vector<double> weights = skinning_weights(s);
  std::vector<double> regressor = joint_regressor(s);
  std::vector<double> shapedirs = shape_bases(s, seed);
  std::vector<double> hand_components[2], hand_mean[2];
  hand_bases(seed, hand_components, hand_mean);
  std::vector<int64_t> lmk_faces, contour_faces;
  std::vector<double> lmk_bary, contour_bary;
  face_landmarks(s, lmk_faces, lmk_bary);
  contour_landmarks(s, contour_faces, contour_bary);

  const std::vector<int> order = vertex_order(vertex_joint_sources(s));
  std::vector<int> where(V);
  for (int n = 0; n < V; ++n) where[order[n]] = n;
  io::Array posedirs = pose_bases(s, weights, where, seed);
  auto reorder_rows = [&](const std::vector<double>& m, size_t row) {
    std::vector<double> out(m.size());
    for (int n = 0; n < V; ++n)
      std::copy_n(m.begin() + size_t(order[n]) * row, row, out.begin() + size_t(n) * row);
    return out;
  };
  std::vector<double> v_template(size_t(V) * 3);
  for (int n = 0; n < V; ++n)
    for (int c = 0; c < 3; ++c) v_template[3 * size_t(n) + c] = s.vertices[order[n]][c];
  std::vector<uint32_t> faces;
  for (const auto& f : s.faces)
    for (uint32_t i : f) faces.push_back(uint32_t(where[i]));
  std::vector<double> regressor_new(regressor.size());
  for (int j = 0; j < kJoints; ++j)
    for (int n = 0; n < V; ++n)
      regressor_new[size_t(j) * V + n] = regressor[size_t(j) * V + order[n]];

  std::vector<uint32_t> kintree(2 * kJoints);
  for (int j = 0; j < kJoints; ++j) {
    kintree[j] = kSmplxParents[j] < 0 ? 4294967295u : uint32_t(kSmplxParents[j]);
    kintree[kJoints + j] = uint32_t(j);
  }
  const size_t F = faces.size() / 3;
  auto f32 = [](const std::vector<double>& v, std::vector<size_t> shape) {
    std::vector<float> f(v.begin(), v.end());
    return io::make_array(std::span<const float>(f), std::move(shape));
  };
  auto u32 = [](const std::vector<uint32_t>& v, std::vector<size_t> shape) {
    return io::make_array(std::span<const uint32_t>(v), std::move(shape));
  };
  auto i64 = [](const std::vector<int64_t>& v, std::vector<size_t> shape) {
    return io::make_array(std::span<const int64_t>(v), std::move(shape));
  };
  const size_t nv = V, nj = kJoints, nh = kHandPose;
  // Moved in one at a time: an initializer list would copy every array, posedirs (61 MB)
  // among them.
  NpzMembers members;
  auto add = [&](const char* key, io::Array array) { members.emplace_back(key, std::move(array)); };
  add("v_template", f32(v_template, {nv, 3}));
  add("f", u32(faces, {F, 3}));
  add("shapedirs", f32(reorder_rows(shapedirs, 3 * (kBodyShapes + kExpressions)),
                       {nv, 3, size_t(kBodyShapes + kExpressions)}));
  add("posedirs", std::move(posedirs));
  add("J_regressor", f32(regressor_new, {nj, nv}));
  add("weights", f32(reorder_rows(weights, nj), {nv, nj}));
  add("kintree_table", u32(kintree, {2, nj}));
  add("hands_componentsl", f32(hand_components[0], {nh, nh}));
  add("hands_componentsr", f32(hand_components[1], {nh, nh}));
  add("hands_meanl", f32(hand_mean[0], {nh}));
  add("hands_meanr", f32(hand_mean[1], {nh}));
  // Signed 64-bit indices: smplx converts these with torch.long and refuses unsigned ones.
  add("lmk_faces_idx", i64(lmk_faces, {lmk_faces.size()}));
  add("lmk_bary_coords", f32(lmk_bary, {lmk_faces.size(), 3}));
  add("dynamic_lmk_faces_idx", i64(contour_faces, {79, 17}));
  add("dynamic_lmk_bary_coords", f32(contour_bary, {79, 17, 3}));
  return members;
}

void write_procedural_model(const std::filesystem::path& path, uint32_t seed,
                            io::NpzCompression compression) {
  io::write_npz(path, procedural_model_arrays(seed), compression);
}

Model load_procedural_model(uint32_t seed) {
  return load_model(procedural_model_arrays(seed),
                    "procedural model (seed " + std::to_string(seed) + ")");
}

}  // namespace vkg::body
