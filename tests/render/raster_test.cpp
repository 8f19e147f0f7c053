// The rasterizer against a CPU projection of the same mesh: silhouette area and bounding
// box, an empty scene, occlusion by depth, the 127 joints on the silhouette, unit normals
// facing the camera, part labels and depth against the CPU z-buffer, and the readback ring.
#include "render/raster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "body/lbs.h"
#include "body/random_pose.h"
#include "render/reference/raster.h"
#include "render/render_motion.h"
#include "render/skinning.h"
#include "tests/body/procedural_fixture.h"
#include "tests/common/test_device.h"

namespace vkg::render {
namespace {

using testing_support::device;
using testing_support::procedural_model;

constexpr uint32_t kSize = 256;

// The rest pose turned to face the fitting camera (180 degrees about x: y up becomes image
// up, the body's front faces -z), its box centred on the optical axis 10 m away.
body::FrameParams<double> facing_camera(const body::Model& model) {
  auto p = body::FrameParams<double>::zero(model);
  p.global_orient = {std::numbers::pi, 0, 0};
  body::Posed<double> posed = body::lbs(model, p);
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (size_t i = 0; i < posed.vertices.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], posed.vertices[i]);
    hi[i % 3] = std::max(hi[i % 3], posed.vertices[i]);
  }
  p.translation = {-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, 10.0};
  return p;
}

struct Render {
  std::vector<std::byte> pixels;
  uint32_t bytes_per_pixel;
  uint32_t samples;
  float value(uint32_t x, uint32_t y, int channel) const {  // float passes
    float f;
    std::memcpy(&f, &pixels[(size_t(y) * kSize + x) * 16 + channel * 4], 4);
    return f;
  }
  uint8_t byte(uint32_t x, uint32_t y, int channel) const {  // shaded pass
    return uint8_t(pixels[(size_t(y) * kSize + x) * 4 + channel]);
  }
  bool body(uint32_t x, uint32_t y) const {
    return bytes_per_pixel == 4 ? byte(x, y, 3) >= 128 : value(x, y, 3) > 0.5f;
  }
  int64_t area() const {
    int64_t n = 0;
    for (uint32_t y = 0; y < kSize; ++y)
      for (uint32_t x = 0; x < kSize; ++x) n += body(x, y);
    return n;
  }
  std::array<int, 4> bounds() const {
    std::array<int, 4> b{int(kSize), int(kSize), -1, -1};
    for (uint32_t y = 0; y < kSize; ++y)
      for (uint32_t x = 0; x < kSize; ++x)
        if (body(x, y)) {
          b = {std::min(b[0], int(x)), std::min(b[1], int(y)), std::max(b[2], int(x)),
               std::max(b[3], int(y))};
        }
    return b;
  }
};

Render render(const body::FrameParams<double>& frame, const Camera& camera, Pass pass,
              uint32_t msaa = 1) {
  const body::Model& model = procedural_model();
  GpuSkinning skinning(device(), model, 1);
  skinning.skin(std::span(&frame, 1));
  RasterOptions options;
  options.width = options.height = kSize;
  options.pass = pass;
  options.msaa = msaa;
  Rasterizer raster(device(), model, skinning.vertices(), options);
  raster.render(0, 0, camera);
  auto px = raster.pixels(0);
  return {std::vector<std::byte>(px.begin(), px.end()), raster.bytes_per_pixel(), raster.samples()};
}

Camera camera_for(const body::Posed<double>& posed) {
  Camera c = fitting_camera(kSize, kSize);
  std::vector<float> points(posed.vertices.begin(), posed.vertices.end());
  fit_depth_range(c, points);
  return c;
}

TEST(Rasterizer, SilhouetteMatchesTheCpuProjection) {
  const body::Model& model = procedural_model();
  auto frame = facing_camera(model);
  body::Posed<double> posed = body::lbs(model, frame);
  Camera camera = camera_for(posed);
  reference::CpuRaster cpu = reference::rasterize(camera, posed.vertices, model.faces);
  ASSERT_GT(cpu.area(), 2000);  // the body covers a good part of the frame

  Render gpu = render(frame, camera, Pass::Parts);
  EXPECT_NEAR(double(gpu.area()), double(cpu.area()), 0.005 * double(cpu.area()));
  auto gb = gpu.bounds(), cb = cpu.bounds();
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(gb[k], cb[k], 1) << "bound " << k;

  // Multisampled shaded pass: alpha is the covered fraction of each pixel, so its sum
  // estimates the area without the bias of thresholding edge pixels.
  Render shaded = render(frame, camera, Pass::Shaded, 4);
  EXPECT_GT(shaded.samples, 1u);
  double coverage = 0;
  for (size_t i = 3; i < shaded.pixels.size(); i += 4) coverage += double(shaded.pixels[i]) / 255;
  EXPECT_NEAR(coverage, double(cpu.area()), 0.01 * double(cpu.area()));
  auto sb = shaded.bounds();
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(sb[k], cb[k], 2) << "bound " << k;
}

TEST(Rasterizer, EmptySceneIsPureBackground) {
  const body::Model& model = procedural_model();
  auto frame = facing_camera(model);
  frame.translation[2] = -10;  // behind the camera
  Camera camera = fitting_camera(kSize, kSize);
  Render gpu = render(frame, camera, Pass::Shaded, 4);
  for (size_t i = 0; i < gpu.pixels.size(); i += 4) {
    ASSERT_EQ(uint8_t(gpu.pixels[i]), 255) << "pixel " << i / 4;
    ASSERT_EQ(uint8_t(gpu.pixels[i + 1]), 255);
    ASSERT_EQ(uint8_t(gpu.pixels[i + 2]), 255);
    ASSERT_EQ(uint8_t(gpu.pixels[i + 3]), 0);
  }
}

TEST(Rasterizer, AnArmInFrontOfTheTorsoOccludesIt) {
  const body::Model& model = procedural_model();
  auto frame = facing_camera(model);
  // Left upper arm straight forward, forearm bent across the chest (rotations about y).
  frame.body_pose[3 * 15 + 1] = -std::numbers::pi / 2;  // joint 16, left shoulder
  frame.body_pose[3 * 17 + 1] = -std::numbers::pi / 2;  // joint 18, left elbow
  body::Posed<double> posed = body::lbs(model, frame);
  Camera camera = camera_for(posed);
  auto joint = [&](int j) {
    return Vec3{posed.joints[3 * j], posed.joints[3 * j + 1], posed.joints[3 * j + 2]};
  };
  Vec3 elbow = joint(18), wrist = joint(20), chest = joint(9);
  Vec3 mid{(elbow[0] + wrist[0]) / 2, (elbow[1] + wrist[1]) / 2, (elbow[2] + wrist[2]) / 2};
  auto at = camera.project(mid);
  uint32_t x = uint32_t(std::lround(at[0])), y = uint32_t(std::lround(at[1]));
  // The forearm is well in front of the chest, and the chest lies behind this pixel.
  ASSERT_LT(camera.to_camera(mid)[2], camera.to_camera(chest)[2] - 0.15);

  Render parts = render(frame, camera, Pass::Parts);
  Render depth = render(frame, camera, Pass::Depth);
  ASSERT_TRUE(parts.body(x, y));
  int label = int(parts.value(x, y, 0));
  EXPECT_TRUE(label == 18 || label == 20) << "label " << label;
  EXPECT_NEAR(depth.value(x, y, 0), camera.to_camera(mid)[2], 0.08);
}

TEST(Rasterizer, TheProjected127JointsLandOnTheSilhouette) {
  const body::Model& model = procedural_model();
  auto frame = facing_camera(model);
  body::RandomPoseRange range;
  range.angle = 0.3;
  auto random = body::random_frames(model, 1, 5, range)[0];
  frame.body_pose = random.body_pose;
  frame.left_hand = random.left_hand;
  frame.right_hand = random.right_hand;
  frame.jaw = random.jaw;
  body::Posed<double> posed = body::lbs(model, frame);
  Camera camera = camera_for(posed);
  Render gpu = render(frame, camera, Pass::Shaded, 4);
  int off = 0;
  for (int j = 0; j < body::kAllJoints; ++j) {
    auto px =
        camera.project({posed.joints[3 * j], posed.joints[3 * j + 1], posed.joints[3 * j + 2]});
    int x = int(std::lround(px[0])), y = int(std::lround(px[1]));
    bool hit = false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (x + dx >= 0 && y + dy >= 0 && x + dx < int(kSize) && y + dy < int(kSize))
          hit = hit || gpu.body(uint32_t(x + dx), uint32_t(y + dy));
    off += !hit;
    EXPECT_TRUE(hit) << "joint " << j << " at (" << x << ", " << y << ")";
  }
  EXPECT_EQ(off, 0);
}

TEST(Rasterizer, NormalsAreUnitAndFaceTheCamera) {
  const body::Model& model = procedural_model();
  auto frame = facing_camera(model);
  body::Posed<double> posed = body::lbs(model, frame);
  Camera camera = camera_for(posed);
  Render gpu = render(frame, camera, Pass::Normal);
  int64_t body = 0, facing = 0;
  double worst = 0;
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      if (!gpu.body(x, y)) {
        ASSERT_EQ(gpu.value(x, y, 0), 0.0f);
        continue;
      }
      double n = std::hypot(gpu.value(x, y, 0), gpu.value(x, y, 1), gpu.value(x, y, 2));
      worst = std::max(worst, std::abs(n - 1));
      ++body;
      facing += gpu.value(x, y, 2) < 0.05f;  // towards the camera is -z
    }
  ASSERT_GT(body, 2000);
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(double(facing), 0.95 * double(body));  // back faces culled, not front faces
}

TEST(Rasterizer, PartLabelsAndDepthMatchTheCpuZBuffer) {
  const body::Model& model = procedural_model();
  auto frame = facing_camera(model);
  auto random = body::random_frames(model, 1, 9, {})[0];
  frame.body_pose = random.body_pose;
  body::Posed<double> posed = body::lbs(model, frame);
  Camera camera = camera_for(posed);
  reference::CpuRaster cpu = reference::rasterize(camera, posed.vertices, model.faces);
  Render parts = render(frame, camera, Pass::Parts);
  Render depth = render(frame, camera, Pass::Depth);
  std::vector<uint32_t> labels = part_labels(model);
  int64_t both = 0, label_ok = 0, depth_ok = 0;
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      int32_t t = cpu.triangle[size_t(y) * kSize + x];
      if (t < 0 || !parts.body(x, y)) continue;
      ++both;
      uint32_t label = uint32_t(parts.value(x, y, 0));
      const uint32_t* f = &model.faces[3 * size_t(t)];
      label_ok += label == labels[f[0]] || label == labels[f[1]] || label == labels[f[2]];
      double z = cpu.depth[size_t(y) * kSize + x];
      depth_ok += std::abs(depth.value(x, y, 0) - z) < 1e-4 * z;
    }
  ASSERT_GT(both, 2000);
  EXPECT_GT(double(label_ok), 0.99 * double(both));
  EXPECT_GT(double(depth_ok), 0.99 * double(both));
}

TEST(Rasterizer, RingSlotsKeepTheirFrames) {
  const body::Model& model = procedural_model();
  std::vector<body::FrameParams<double>> frames = {facing_camera(model), facing_camera(model)};
  frames[1].translation[0] += 0.5;  // moved right
  GpuSkinning skinning(device(), model, 2);
  skinning.skin(frames);
  RasterOptions options;
  options.width = options.height = kSize;
  Rasterizer raster(device(), model, skinning.vertices(), options);
  ASSERT_EQ(raster.ring_size(), 2u);
  Camera camera = camera_for(body::lbs(model, frames[0]));
  raster.render(0, 0, camera);
  std::vector<std::byte> first(raster.pixels(0).begin(), raster.pixels(0).end());
  raster.render(1, 1, camera);
  EXPECT_TRUE(std::equal(first.begin(), first.end(), raster.pixels(0).begin()));
  EXPECT_FALSE(std::equal(first.begin(), first.end(), raster.pixels(1).begin()));
  EXPECT_THROW(raster.render(0, 2, camera), std::out_of_range);
}

// covered_pixels holds every pixel the CPU rasterizer covers, with little to spare; a point
// behind the camera gives the whole image, points off the image nothing.
TEST(Rasterizer, CoveredPixelsHoldTheSilhouette) {
  const body::Model& model = procedural_model();
  auto frame = facing_camera(model);
  frame.translation[2] = 25;  // about half the image wide
  body::Posed<double> posed = body::lbs(model, frame);
  Camera camera = camera_for(posed);
  std::vector<float> points(posed.vertices.begin(), posed.vertices.end());
  PixelRect r = covered_pixels(camera, points);
  auto b = reference::rasterize(camera, posed.vertices, model.faces).bounds();
  ASSERT_GE(b[2], b[0]);
  EXPECT_LE(int(r.x), b[0]);
  EXPECT_LE(int(r.y), b[1]);
  EXPECT_GE(int(r.x + r.width) - 1, b[2]);
  EXPECT_GE(int(r.y + r.height) - 1, b[3]);
  // 2 pixels of slack + corners short of pixel centres; at 25 m a pixel is 2.1 cm, wider than
  // the fingers and the palm's end, so the drawn silhouette may stop a few pixels short of
  // the fingertip vertices.
  EXPECT_LE(b[0] - int(r.x), 8);
  EXPECT_LE(int(r.x + r.width) - 1 - b[2], 8);
  EXPECT_LT(r.width, kSize * 3 / 4);

  std::vector<float> behind = points;
  behind[2] = -1;
  EXPECT_EQ(covered_pixels(camera, behind), (PixelRect{0, 0, kSize, kSize}));
  std::vector<float> nan = points;
  nan[0] = std::nanf("");
  EXPECT_EQ(covered_pixels(camera, nan), (PixelRect{0, 0, kSize, kSize}));
  std::vector<float> aside = {100, 0, 10, 120, 1, 10};  // far right of the image
  EXPECT_TRUE(covered_pixels(camera, aside).empty());
  EXPECT_EQ(unite(PixelRect{2, 3, 4, 5}, PixelRect{10, 1, 2, 2}), (PixelRect{2, 1, 10, 7}));
}

// Rendering only the covered area gives the whole-image render byte for byte, also in a slot
// whose previous frame lay elsewhere; an empty area is a frame of background.
TEST(Rasterizer, RestrictedAreaRendersTheSameFrame) {
  const body::Model& model = procedural_model();
  std::vector<body::FrameParams<double>> frames = {facing_camera(model), facing_camera(model)};
  for (auto& f : frames) f.translation[2] = 25;  // about half the image wide
  frames[1].translation[0] += 1.0;               // about 50 pixels to the right
  GpuSkinning skinning(device(), model, 2);
  skinning.skin(frames);
  std::vector<float> positions = skinning.download_positions(2);
  size_t floats = size_t(model.num_vertices) * 3;
  Camera camera = camera_for(body::lbs(model, frames[0]));
  for (auto [pass, msaa] : {std::pair{Pass::Shaded, 4u}, std::pair{Pass::Normal, 1u}}) {
    RasterOptions options;
    options.width = options.height = kSize;
    options.pass = pass;
    options.msaa = msaa;
    options.ring = 1;
    Rasterizer whole(device(), model, skinning.vertices(), options);
    Rasterizer part(device(), model, skinning.vertices(), options);
    for (uint32_t f = 0; f < 2; ++f) {
      SCOPED_TRACE("pass " + std::to_string(int(pass)) + ", frame " + std::to_string(f));
      whole.render(0, f, camera);
      PixelRect area = covered_pixels(camera, std::span(positions).subspan(f * floats, floats));
      ASSERT_LT(area.width, kSize * 3 / 4);
      part.restrict_to(area);
      part.render(0, f, camera);
      auto a = whole.pixels(0), b = part.pixels(0);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
    }
    part.restrict_to({});
    part.render(0, 0, camera);
    Camera away = camera;  // the body far left of the image
    away.cx = -1e4;
    whole.render(0, 0, away);
    auto a = whole.pixels(0), b = part.pixels(0);
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
  }
}

// The floor: present in the shaded pass beside the body, darker near the feet (the contact
// shadow) than far from them, and absent from the conditioning maps.
TEST(Rasterizer, FloorWithAContactShadowInTheShadedPassOnly) {
  const body::Model& model = procedural_model();
  body::Motion motion;
  motion.frames = 1;
  motion.poses.assign(165, 0.0);
  motion.poses[0] = std::numbers::pi;
  motion.translation = {0, 0, 10};
  motion.betas.assign(10, 0.0);
  motion.expressions.assign(10, 0.0);
  MeasuredMotion measured = measure_motion(device(), model, motion);
  Floor floor = floor_under(measured);
  body::Posed<double> posed = body::lbs(model, motion.frame(model, 0));
  // On the floor: beside the left heel (10 cm to the body's left), and 1.2 m further out.
  const double* heel = &posed.joints[3 * 62];
  auto on_floor = [&](double outward) {
    Vec3 p{heel[0], floor.centre[1], heel[2]};  // the floor is y = const here (y down)
    p[0] += outward;  // +x is the body's left (the orientation only turns about x)
    return p;
  };
  // A camera above and in front, looking down at the feet (fitting convention: y down).
  Camera camera = fitting_camera(kSize, kSize);
  camera.fx = camera.fy = 300;
  Vec3 eye{0, floor.centre[1] - 2.5, 5}, target{0, floor.centre[1], 10};
  Vec3 z{target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
  double zn = std::hypot(z[0], z[1], z[2]);
  for (double& c : z) c /= zn;
  Vec3 y{0, 1 - z[1] * z[1], -z[1] * z[2]};  // down, made perpendicular to z
  double yn = std::hypot(y[0], y[1], y[2]);
  for (double& c : y) c /= yn;
  Vec3 x{y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0]};
  camera.rotation = {x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]};
  for (int r = 0; r < 3; ++r)
    camera.translation[r] =
        -(camera.rotation[3 * r] * eye[0] + camera.rotation[3 * r + 1] * eye[1] +
          camera.rotation[3 * r + 2] * eye[2]);
  camera.near = 1;
  camera.far = 20;
  auto render_with = [&](Pass pass, bool with_floor) {
    RenderJob job;
    job.raster.width = job.raster.height = kSize;
    job.raster.pass = pass;
    job.fixed_camera = camera;
    job.floor = with_floor;
    Render out{{}, pass == Pass::Shaded ? 4u : 16u, 1};
    render_motion(device(), model, motion, job, [&](int64_t, std::span<const std::byte> px) {
      out.pixels.assign(px.begin(), px.end());
    });
    return out;
  };
  Render with = render_with(Pass::Shaded, true), without = render_with(Pass::Shaded, false);
  auto pixel_of = [&](const Vec3& p) {
    auto uv = camera.project(p);
    return std::pair<uint32_t, uint32_t>(uint32_t(std::lround(uv[0])),
                                         uint32_t(std::lround(uv[1])));
  };
  auto [nx, ny] = pixel_of(on_floor(0.1));
  auto [fx, fy] = pixel_of(on_floor(1.2));
  ASSERT_LT(std::max({nx, ny, fx, fy}), kSize);
  EXPECT_EQ(without.byte(fx, fy, 0), 255);  // background without a floor
  EXPECT_EQ(without.byte(nx, ny, 0), 255) << "the near point is not on the body";
  int near = with.byte(nx, ny, 0), far = with.byte(fx, fy, 0);
  EXPECT_LT(far, 250);  // the floor, a little darker than the background
  EXPECT_LT(near, far - 15) << "contact shadow beside the heel";

  Render depth = render_with(Pass::Depth, true);
  EXPECT_EQ(depth.value(fx, fy, 3), 0.0f);  // no floor in the conditioning maps
}

// The recorder places image barriers itself: one before the first draw (attachments from
// UNDEFINED to their attachment layouts), one before each copy-out (colour to
// TRANSFER_SRC), one before a second draw into the same images (back to attachment
// layouts, and the write-after-read on the resolved image); a copy into a buffer the host
// will read needs nothing more. Replays give the same pixels.
TEST(RecorderImages, BarriersAndLayoutTransitionsArePlacedByTheRecorder) {
  const body::Model& model = procedural_model();
  auto frame = facing_camera(model);
  GpuSkinning skinning(device(), model, 1);
  skinning.skin(std::span(&frame, 1));
  Image colour(device(), kSize, kSize, VK_FORMAT_R8G8B8A8_UNORM, VK_SAMPLE_COUNT_4_BIT);
  Image resolve(device(), kSize, kSize, VK_FORMAT_R8G8B8A8_UNORM);
  Image depth(device(), kSize, kSize, VK_FORMAT_D32_SFLOAT, VK_SAMPLE_COUNT_4_BIT);
  RenderTarget target(device(), colour, &resolve, depth);
  GraphicsPipeline pipeline(device(), target,
                            {"mesh.vert",
                             "mesh.frag",
                             {Binding::Read, Binding::Read, Binding::Read, Binding::Read},
                             {0},
                             true});
  std::vector<uint32_t> labels = part_labels(model);
  Buffer faces = Buffer::of(device(), std::span<const uint32_t>(model.faces));
  Buffer parts = Buffer::of(device(), std::span<const uint32_t>(labels));
  Buffer block(device(), 192, MemoryUse::Host);
  Camera camera = camera_for(body::lbs(model, frame));
  {
    // The MeshFrame block as raster.cpp fills it: rows of R, t, intrinsics, viewport, colour,
    // offsets (first vertex, first joint, vertices per frame), no floor.
    float f[48] = {1,
                   0,
                   0,
                   0,
                   0,
                   1,
                   0,
                   0,
                   0,
                   0,
                   1,
                   0,
                   0,
                   0,
                   0,
                   0,
                   float(camera.fx),
                   float(camera.fy),
                   float(camera.cx),
                   float(camera.cy),
                   float(kSize),
                   float(kSize),
                   float(camera.near),
                   float(camera.far),
                   0.7f,
                   0.7f,
                   0.7f,
                   0};
    uint32_t vertices = uint32_t(model.num_vertices);
    std::memcpy(&f[30], &vertices, 4);
    block.upload(f, sizeof(f));
  }
  Buffer joints(device(), 16);
  Buffer first(device(), VkDeviceSize(kSize) * kSize * 4, MemoryUse::Host);
  Buffer second(device(), first.size(), MemoryUse::Host);
  Recording rec(device());
  rec.draw(target, pipeline, {{skinning.vertices(), parts, block, joints}}, faces, {1, 1, 1, 0});
  EXPECT_EQ(rec.barrier_count(), 1u);
  rec.copy(resolve, first);
  EXPECT_EQ(rec.barrier_count(), 2u);
  rec.draw(target, pipeline, {{skinning.vertices(), parts, block, joints}}, faces, {0, 0, 0, 0});
  EXPECT_EQ(rec.barrier_count(), 3u);
  rec.copy(resolve, second);
  EXPECT_EQ(rec.barrier_count(), 4u);
  rec.submit();
  auto a = first.download<uint8_t>(), b = second.download<uint8_t>();
  EXPECT_EQ(a[3], 0);    // corner: background, alpha 0
  EXPECT_EQ(a[0], 255);  // white clear
  EXPECT_EQ(b[0], 0);    // black clear in the second pass
  size_t centre = (size_t(kSize / 2) * kSize + kSize / 2) * 4;
  EXPECT_EQ(a[centre + 3], 255);  // the body
  EXPECT_EQ(a[centre], b[centre]);
  rec.submit();  // a replay starts the images from UNDEFINED again
  EXPECT_EQ(first.download<uint8_t>(), a);
}

}  // namespace
}  // namespace vkg::render
