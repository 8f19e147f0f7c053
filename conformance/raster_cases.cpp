// The rasterizer (mesh.vert + mesh.frag, depth pass) against the CPU reference z-buffer
// (render/reference/raster.h) on the procedural model: awkward image sizes (a few pixels, odd and
// non-square; even widths put a pixel centre on the principal point, so that a few pixels
// still hit the body), random poses, a framing camera. Depth is compared where both cover a pixel;
// pixels that only one of them covers (ties on shared edges, which the two break by
// different rules) may be at most 1 % of the covered ones, else each counts as a failure.
// Depth tolerance: camera z of about 10 m goes through a float32 transform and the driver's
// float32 perspective-correct interpolation (observed up to 1e-5 relative).
#include <algorithm>
#include <cmath>
#include <string>

#include "body/joint_map.h"
#include "body/lbs.h"
#include "body/procedural.h"
#include "body/random_pose.h"
#include "conformance/families.h"
#include "render/camera.h"
#include "render/raster.h"
#include "render/reference/raster.h"
#include "render/skinning.h"

namespace vkg::conformance {
namespace {

const body::Model& model() {
  static const body::Model m = body::load_procedural_model();
  return m;
}

Result run_raster(Device& device, uint32_t width, uint32_t height, uint32_t seed,
                  const Tolerance& tol) {
  body::RandomPoseRange range;
  range.angle = 0.5;
  range.translation = 0.5;
  body::FrameParams<double> frame = body::random_frames(model(), 1, seed, range)[0];
  body::Posed<double> posed = body::lbs(model(), frame);
  std::vector<float> points(posed.vertices.begin(), posed.vertices.end());
  auto joint = [&](int j, int k) { return posed.joints[3 * size_t(j) + k]; };
  render::Vec3 up{}, side{};
  for (int k = 0; k < 3; ++k) {
    up[k] = joint(12, k) - joint(0, k);
    side[k] = joint(1, k) - joint(2, k);
  }
  render::Vec3 forward{side[1] * up[2] - side[2] * up[1], side[2] * up[0] - side[0] * up[2],
                       side[0] * up[1] - side[1] * up[0]};
  render::Camera camera = render::framing_camera({points, up, forward}, width, height);

  render::GpuSkinning skinning(device, model(), 1);
  skinning.skin(std::span(&frame, 1));
  render::RasterOptions options;
  options.width = width;
  options.height = height;
  options.pass = render::Pass::Depth;
  render::Rasterizer raster(device, model(), skinning.vertices(), options);
  raster.render(0, 0, camera);
  const float* gpu = reinterpret_cast<const float*>(raster.pixels(0).data());

  render::reference::CpuRaster ref =
      render::reference::rasterize(camera, posed.vertices, model().faces);
  std::vector<float> gpu_depth;
  std::vector<double> ref_depth;
  size_t only_one = 0, covered = 0;
  for (size_t i = 0; i < size_t(width) * height; ++i) {
    bool g = gpu[4 * i + 3] > 0.5f, r = ref.triangle[i] >= 0;
    covered += g || r;
    if (g != r) ++only_one;
    if (g && r) {
      gpu_depth.push_back(gpu[4 * i]);
      ref_depth.push_back(ref.depth[i]);
    }
  }
  Result result = compare(gpu_depth, ref_depth, tol);
  if (double(only_one) > std::max(1.0, 0.01 * double(covered))) {
    result.failures += only_one;
    if (result.first_failure.empty())
      result.first_failure = "coverage differs at " + std::to_string(only_one) + " of " +
                             std::to_string(covered) + " pixels";
  }
  return result;
}

}  // namespace

std::vector<Case> raster_cases() {
  std::vector<Case> cases;
  const uint32_t sizes[][2] = {{11, 7},  {4, 29},  {7, 13},   {17, 33},
                               {33, 17}, {64, 48}, {127, 65}, {96, 256}};
  uint32_t seed = 300;
  for (const auto& s : sizes) {
    uint32_t w = s[0], h = s[1], case_seed = seed++;
    cases.push_back({"raster_depth",
                     std::to_string(w) + "x" + std::to_string(h),
                     {1e-7, 5e-5},
                     [w, h, case_seed](Device& device, const Tolerance& tol) {
                       return run_raster(device, w, h, case_seed, tol);
                     }});
  }
  return cases;
}

}  // namespace vkg::conformance
