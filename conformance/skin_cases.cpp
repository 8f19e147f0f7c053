// GPU skinning (render/skinning.h) against the double CPU reference LBS (body/lbs.h) on the
// procedural model: random shapes, expressions, translations and poses from small to large
// angles (beyond pi), over several batch sizes. Positions and the 127 joints are judged
// relative to each point's distance from the origin; normals relative to how far float
// rounding of the positions can turn them (see normal_scales). Every case runs the whole
// pipeline: skin_chain, skin_vertices, skin_normals and skin_joints with the GEMMs.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "body/lbs.h"
#include "body/normals.h"
#include "body/procedural.h"
#include "body/random_pose.h"
#include "conformance/families.h"
#include "render/skinning.h"

namespace vkg::conformance {
namespace {

const body::Model& procedural_model() {
  static const body::Model model = body::load_procedural_model();
  return model;
}

enum class Quantity { Positions, Joints, Normals };

struct Outputs {
  std::vector<float> gpu[3];
  std::vector<double> reference[3];
  std::vector<double> scale[3];
};

// Positions and joints: each coordinate's scale is the length of its point, so "relative"
// means relative to where the point is, not to a coordinate that happens to be near zero.
std::vector<double> point_scales(const std::vector<double>& points) {
  std::vector<double> scale(points.size());
  for (size_t i = 0; i < points.size(); i += 3) {
    double n = std::sqrt(points[i] * points[i] + points[i + 1] * points[i + 1] +
                         points[i + 2] * points[i + 2]);
    scale[i] = scale[i + 1] = scale[i + 2] = n;
  }
  return scale;
}

// Normals: a relative position error d of points of size |p| turns a face normal by about
// d |p| / e for an edge of length e, and summing face normals that nearly cancel (folds of
// wildly posed meshes) magnifies that by sum |n_f| / |sum n_f|. The scale is the product.
std::vector<double> normal_scales(const std::vector<double>& v, const std::vector<uint32_t>& faces,
                                  size_t frames) {
  const size_t n3 = v.size() / frames;
  std::vector<double> scale(v.size(), 0.0);
  for (size_t t = 0; t < frames; ++t) {
    const double* p = v.data() + t * n3;
    std::vector<double> shortest(n3 / 3, 1e30), magnitude(n3 / 3, 0.0), sum(n3, 0.0);
    for (size_t f = 0; f < faces.size(); f += 3) {
      const double *a = p + 3 * faces[f], *b = p + 3 * faces[f + 1], *c = p + 3 * faces[f + 2];
      double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                     e1[0] * e2[1] - e1[1] * e2[0]};
      for (int k = 0; k < 3; ++k) {
        size_t i = faces[f + k], j = faces[f + (k + 1) % 3];
        double e = std::hypot(p[3 * i] - p[3 * j], p[3 * i + 1] - p[3 * j + 1],
                              p[3 * i + 2] - p[3 * j + 2]);
        shortest[i] = std::min(shortest[i], e);
        shortest[j] = std::min(shortest[j], e);
        magnitude[i] += std::hypot(n[0], n[1], n[2]);
        for (int c3 = 0; c3 < 3; ++c3) sum[3 * i + c3] += n[c3];
      }
    }
    for (size_t i = 0; i < n3 / 3; ++i) {
      double total = std::hypot(sum[3 * i], sum[3 * i + 1], sum[3 * i + 2]);
      double s = std::hypot(p[3 * i], p[3 * i + 1], p[3 * i + 2]) / std::max(shortest[i], 1e-9) *
                 magnitude[i] / std::max(total, 1e-30);
      for (int c = 0; c < 3; ++c) scale[t * n3 + 3 * i + c] = s;
    }
  }
  return scale;
}

// One GPU run and one reference run per configuration, shared by its three cases; only
// host vectors are kept, never device objects.
const Outputs& outputs(Device& device, int frames, double angle, uint32_t seed) {
  static std::mutex mutex;
  static std::map<std::tuple<Device*, int, uint32_t>, Outputs> memo;
  std::lock_guard lock(mutex);
  auto key = std::tuple{&device, frames, seed};
  if (auto it = memo.find(key); it != memo.end()) return it->second;
  const body::Model& model = procedural_model();
  body::RandomPoseRange range;
  range.angle = angle;
  auto params = body::random_frames(model, frames, seed, range);
  Outputs out;
  {
    render::GpuSkinning gpu(device, model, uint32_t(frames));
    gpu.skin(params);
    out.gpu[0] = gpu.download_positions(frames);
    out.gpu[1] = gpu.download_joints(frames);
    out.gpu[2] = gpu.download_normals(frames);
  }
  for (const auto& p : params) {
    body::Posed<double> posed = body::lbs(model, p);
    std::vector<double> normals = body::vertex_normals(posed.vertices, model.faces);
    auto& r = out.reference;
    r[0].insert(r[0].end(), posed.vertices.begin(), posed.vertices.end());
    r[1].insert(r[1].end(), posed.joints.begin(), posed.joints.end());
    r[2].insert(r[2].end(), normals.begin(), normals.end());
  }
  out.scale[0] = point_scales(out.reference[0]);
  out.scale[1] = point_scales(out.reference[1]);
  out.scale[2] = normal_scales(out.reference[0], model.faces, size_t(frames));
  return memo.emplace(key, std::move(out)).first->second;
}

Result run_skinning(Device& device, int frames, double angle, uint32_t seed, Quantity quantity,
                    const Tolerance& tol) {
  const Outputs& o = outputs(device, frames, angle, seed);
  int q = int(quantity);
  return compare(o.gpu[q], o.reference[q], tol, o.scale[q]);
}

}  // namespace

std::vector<Case> skin_cases() {
  std::vector<Case> cases;
  uint32_t seed = 4000;
  const struct {
    int frames;
    double angle;
  } configs[] = {{1, 0.3}, {3, 1.0}, {13, 2.0}, {33, 3.5}};
  const struct {
    const char* kernel;
    Quantity quantity;
    Tolerance tolerance;
  } kinds[] = {{"skin_vertices", Quantity::Positions, {1e-6, 1e-5}},
               {"skin_joints", Quantity::Joints, {1e-6, 1e-5}},
               {"skin_normals", Quantity::Normals, {1e-5, 3e-6}}};
  for (auto c : configs) {
    uint32_t case_seed = seed++;
    for (auto k : kinds)
      cases.push_back(
          {k.kernel,
           "frames=" + std::to_string(c.frames) + " angle<=" + std::to_string(c.angle).substr(0, 3),
           k.tolerance, [c, case_seed, k](Device& device, const Tolerance& tol) {
             return run_skinning(device, c.frames, c.angle, case_seed, k.quantity, tol);
           }});
  }
  return cases;
}

}  // namespace vkg::conformance
