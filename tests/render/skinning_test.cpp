// GPU skinning: many frames over several batches (full and partial, recordings replayed)
// against the CPU reference, the vertex-buffer layout, and argument checks. The per-kernel
// GPU-vs-CPU cases live in conformance/skin_cases.cpp.
#include "render/skinning.h"

#include <gtest/gtest.h>

#include <cmath>

#include "body/lbs.h"
#include "body/random_pose.h"
#include "tests/body/procedural_fixture.h"
#include "tests/common/test_device.h"

namespace vkg::render {
namespace {

using testing_support::procedural_model;

// Largest |gpu - ref| / |ref point| over every coordinate of every point.
double max_relative_error(const std::vector<float>& gpu, const std::vector<double>& ref) {
  double worst = 0;
  for (size_t i = 0; i < ref.size(); i += 3) {
    double size = std::hypot(ref[i], ref[i + 1], ref[i + 2]);
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(gpu[i + c] - ref[i + c]) / std::max(size, 1e-3));
  }
  return worst;
}

TEST(GpuSkinning, ManyFramesInFullAndPartialBatchesMatchTheReference) {
  const body::Model& model = procedural_model();
  GpuSkinning gpu(testing_support::device(), model, 16);
  body::RandomPoseRange range;
  range.angle = 2.5;  // large angles
  auto frames = body::random_frames(model, 40, 77, range);
  double worst_vertex = 0, worst_joint = 0;
  for (int pass = 0; pass < 2; ++pass)  // the second pass replays the recorded batches
    for (size_t first = 0; first < frames.size(); first += 16) {
      size_t count = std::min<size_t>(16, frames.size() - first);
      gpu.skin(std::span(frames).subspan(first, count));
      std::vector<float> v = gpu.download_positions(uint32_t(count));
      std::vector<float> j = gpu.download_joints(uint32_t(count));
      for (size_t t = 0; t < count; t += pass == 0 ? 1 : 5) {
        body::Posed<double> ref = body::lbs(model, frames[first + t]);
        const size_t nv = ref.vertices.size(), nj = ref.joints.size();
        worst_vertex = std::max(
            worst_vertex,
            max_relative_error(std::vector<float>(v.begin() + t * nv, v.begin() + (t + 1) * nv),
                               ref.vertices));
        worst_joint = std::max(
            worst_joint,
            max_relative_error(std::vector<float>(j.begin() + t * nj, j.begin() + (t + 1) * nj),
                               ref.joints));
      }
    }
  EXPECT_LE(worst_vertex, 1e-5);
  EXPECT_LE(worst_joint, 1e-5);
}

TEST(GpuSkinning, VertexBufferInterleavesPositionsAndUnitNormals) {
  const body::Model& model = procedural_model();
  GpuSkinning gpu(testing_support::device(), model, 2);
  auto frames = body::random_frames(model, 2, 5);
  gpu.skin(frames);
  std::vector<float> raw = gpu.vertices().download<float>();
  ASSERT_EQ(raw.size(), size_t(2) * model.num_vertices * kSkinnedVertexFloats);
  std::vector<float> positions = gpu.download_positions(2), normals = gpu.download_normals(2);
  for (size_t i = 0; i < size_t(2) * model.num_vertices; ++i) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(raw[i * 6 + c], positions[i * 3 + c]);
      ASSERT_EQ(raw[i * 6 + 3 + c], normals[i * 3 + c]);
    }
    double n = std::hypot(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    ASSERT_NEAR(n, 1.0, 1e-5) << i;
  }
  // At rest, the normal at the nose tip points forward and the one at a heel backwards.
  gpu.skin(std::vector{body::FrameParams<double>::zero(model)});
  normals = gpu.download_normals(1);
  EXPECT_GT(normals[3 * 9120 + 2], 0.9);
  EXPECT_LT(normals[3 * 8846 + 2], -0.3);
}

TEST(GpuSkinning, RejectsMoreFramesThanItsBatchAndWrongCoefficientCounts) {
  const body::Model& model = procedural_model();
  GpuSkinning gpu(testing_support::device(), model, 2);
  EXPECT_THROW(gpu.skin(body::random_frames(model, 3, 1)), std::invalid_argument);
  auto frames = body::random_frames(model, 1, 1);
  frames[0].betas.pop_back();
  EXPECT_THROW(gpu.skin(frames), std::invalid_argument);
  frames[0].expression.push_back(0.5);  // right total, wrong split
  EXPECT_THROW(gpu.skin(frames), std::invalid_argument);
}

}  // namespace
}  // namespace vkg::render
