// Frames converted to yuv420p on the GPU for the encoder: the rasterizer's planes are the CPU
// conversion (render/reference/yuv420.h) of its own RGBA frame byte for byte, also after the
// render area moved and for an empty area; render_motion's marked yuv420p frames are the
// conversion of the marked RGBA frames, so the mark patched in on the host leaves no seam.
#include <gtest/gtest.h>

#include <cstring>
#include <numbers>

#include "body/params.h"
#include "render/raster.h"
#include "render/reference/yuv420.h"
#include "render/render_motion.h"
#include "render/skinning.h"
#include "tests/body/procedural_fixture.h"
#include "tests/common/test_device.h"

namespace vkg::render {
namespace {

using testing_support::device;
using testing_support::procedural_model;

std::vector<uint8_t> converted(std::span<const std::byte> rgba, uint32_t width, uint32_t height) {
  std::vector<uint32_t> texels(rgba.size() / 4);
  std::memcpy(texels.data(), rgba.data(), rgba.size());
  std::vector<uint8_t> planes(reference::yuv420_bytes(width, height));
  reference::rgba_to_yuv420(texels, width, height, {0, 0, width, height}, planes);
  return planes;
}

bool same(std::span<const std::byte> a, const std::vector<uint8_t>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), b.size()) == 0;
}

// The body facing the fitting camera 10 m away, `shift` metres to the right.
body::FrameParams<double> facing(double shift) {
  auto p = body::FrameParams<double>::zero(procedural_model());
  p.global_orient = {std::numbers::pi, 0, 0};
  p.translation = {shift, 0.3, 10};
  return p;
}

TEST(Yuv420, RasterizerPlanesAreTheConversionOfItsRgbaFrame) {
  const body::Model& model = procedural_model();
  std::vector<body::FrameParams<double>> frames = {facing(0), facing(1.0)};
  GpuSkinning skinning(device(), model, 2);
  skinning.skin(frames);
  std::vector<float> positions = skinning.download_positions(2);
  size_t floats = size_t(model.num_vertices) * 3;
  constexpr uint32_t kWidth = 248, kHeight = 186;  // 31 blocks of 8 pixels a row
  RasterOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.ring = 1;
  options.yuv420 = true;
  Rasterizer raster(device(), model, skinning.vertices(), options);
  Camera camera = fitting_camera(kWidth, kHeight);
  camera.near = 8;
  camera.far = 12;
  raster.render(0, 0, camera);
  EXPECT_TRUE(same(raster.yuv420(0), converted(raster.pixels(0), kWidth, kHeight)));
  // A smaller area elsewhere, starting on an odd row: rows the old frame left must be
  // background again in both.
  PixelRect area = covered_pixels(camera, std::span(positions).subspan(floats, floats));
  area.y |= 1;
  ASSERT_LT(area.width, kWidth * 3 / 4);
  raster.restrict_to(area);
  raster.render(0, 1, camera);
  EXPECT_TRUE(same(raster.yuv420(0), converted(raster.pixels(0), kWidth, kHeight)));
  raster.restrict_to({});
  raster.render(0, 0, camera);
  std::vector<uint8_t> background = converted(raster.pixels(0), kWidth, kHeight);
  EXPECT_TRUE(same(raster.yuv420(0), background));
  EXPECT_EQ(background[0], 235);  // white, limited range
  EXPECT_EQ(background.back(), 128);

  options.width = 252;  // even, but not whole 8-pixel blocks
  EXPECT_THROW(Rasterizer(device(), model, skinning.vertices(), options), std::invalid_argument);
  RasterOptions rgba_only;
  rgba_only.width = rgba_only.height = 64;
  Rasterizer plain(device(), model, skinning.vertices(), rgba_only);
  EXPECT_THROW(plain.yuv420(0), std::logic_error);
}

TEST(Yuv420, MarkedFramesOfRenderMotionAreTheConvertedMarkedRgbaFrames) {
  const body::Model& model = procedural_model();
  body::Motion motion;
  motion.frames = 3;
  for (int t = 0; t < 3; ++t) {
    auto f = facing(0.2 * t);
    auto pose = body::to_full_pose(f);
    motion.poses.insert(motion.poses.end(), pose.begin(), pose.end());
    motion.translation.insert(motion.translation.end(), f.translation.begin(), f.translation.end());
  }
  motion.betas.assign(10, 0.0);
  motion.expressions.assign(30, 0.0);
  auto frames_of = [&](bool yuv420, bool mark) {
    RenderJob job;
    job.raster.width = 320;
    job.raster.height = 240;
    job.mark = mark;
    job.yuv420 = yuv420;
    std::vector<std::vector<std::byte>> out;
    render_motion(device(), model, motion, job, [&](int64_t, std::span<const std::byte> px) {
      out.emplace_back(px.begin(), px.end());
    });
    return out;
  };
  auto rgba = frames_of(false, true), yuv = frames_of(true, true), plain = frames_of(true, false);
  RenderJob normals;
  normals.raster.pass = Pass::Normal;
  normals.yuv420 = true;
  EXPECT_THROW(render_motion(device(), model, motion, normals, [](int64_t, auto) {}),
               std::invalid_argument);
  ASSERT_EQ(rgba.size(), 3u);
  ASSERT_EQ(yuv.size(), 3u);
  for (size_t t = 0; t < 3; ++t) {
    SCOPED_TRACE("frame " + std::to_string(t));
    EXPECT_TRUE(same(yuv[t], converted(rgba[t], 320, 240)));
    EXPECT_FALSE(yuv[t] == plain[t]) << "the mark is in the yuv420p frame";
  }
}

}  // namespace
}  // namespace vkg::render
