// Rendered frames per second: skinning + rasterization (4x MSAA, of the pixels the meshes
// can touch) + readback at 512x512 and 1080x1080, and `render` end to end (those plus the
// GPU's yuv420p conversion, the mark and libx264 veryfast through the ffmpeg pipe) beside
// libx264 alone encoding the same frames, at 1080x1080.
#include <unistd.h>
#include <filesystem>
#include <string>

#include "body/motion.h"
#include "body/procedural.h"
#include "body/random_pose.h"
#include "render/raster.h"
#include "render/render_motion.h"
#include "render/skinning.h"
#include "render/video.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

constexpr uint32_t kRenderBatch = 32;
constexpr int kVideoFrames = 90;

const body::Model& render_model() {
  static const body::Model m = body::load_procedural_model();
  return m;
}

// Speaker-like clips: small random pose changes, the body facing the fitting camera. Two
// framings: 25 m away (the whole body, about 340 px tall, a small share of the frame) and the
// synthetic speaker's (synthetic/gesture_rules.h: 5 m away, the pelvis 0.43 m below the image
// centre, pelvis to head filling most of the height), as `speak` frames it. The random poses
// (every joint within 0.25 rad, a new draw each frame) spread the arms wider and change
// more from frame to frame than speech gestures, so the speaker rows run below `speak`.
enum class Framing { WholeBody, Speaker };

body::Motion make_motion(Framing framing) {
  body::RandomPoseRange range;
  range.angle = 0.25;
  range.translation = 0;
  auto frames = body::random_frames(render_model(), kVideoFrames, 99, range);
  // The rest pelvis (joint 0): the regressor's first row applied to the template.
  double pelvis_y = 0;
  for (int v = 0; v < render_model().num_vertices; ++v)
    pelvis_y +=
        render_model().j_regressor[size_t(v)] * render_model().v_template[3 * size_t(v) + 1];
  body::Motion out;
  out.frames = kVideoFrames;
  for (auto& f : frames) {
    // A half turn about x: the body's +y (up) becomes the camera's -y (image up).
    f.global_orient = {3.14159265358979, 0, 0};
    f.translation = framing == Framing::WholeBody ? std::array<double, 3>{0, 0.3, 25}
                                                  : std::array<double, 3>{0, 0.43 + pelvis_y, 5};
    auto pose = body::to_full_pose(f);
    out.poses.insert(out.poses.end(), pose.begin(), pose.end());
    out.translation.insert(out.translation.end(), f.translation.begin(), f.translation.end());
    out.expressions.insert(out.expressions.end(), 10, 0.0);
  }
  out.betas.assign(10, 0.0);
  return out;
}

const body::Motion& motion(Framing framing) {
  static const body::Motion whole = make_motion(Framing::WholeBody);
  static const body::Motion speaker = make_motion(Framing::Speaker);
  return framing == Framing::WholeBody ? whole : speaker;
}

std::filesystem::path scratch_video() {
  return std::filesystem::temp_directory_path() /
         ("vkgesture-bench-" + std::to_string(getpid()) + ".mp4");
}

void run_raster(benchmark::State& state, uint32_t size, Framing framing) {
  std::vector<body::FrameParams<double>> frames;
  for (int t = 0; t < int(kRenderBatch); ++t)
    frames.push_back(motion(framing).frame(render_model(), t));
  render::GpuSkinning skinning(device(), render_model(), kRenderBatch);
  render::RasterOptions options;
  options.width = options.height = size;
  render::Rasterizer raster(device(), render_model(), skinning.vertices(), options);
  render::Camera camera = render::fitting_camera(size, size);
  double depth = framing == Framing::WholeBody ? 25 : 5;
  camera.near = depth - 5;
  camera.far = depth + 5;
  std::vector<std::byte> out(size_t(size) * size * 4);
  std::vector<float> skinned(size_t(kRenderBatch) * render_model().num_vertices *
                             render::kSkinnedVertexFloats);
  for (auto _ : state) {
    skinning.skin(frames);
    // As render_motion does: only the pixels the batch's meshes can touch.
    skinning.vertices().download(skinned.data(), skinned.size() * 4);
    raster.restrict_to(render::covered_pixels(camera, skinned, render::kSkinnedVertexFloats));
    for (uint32_t i = 0; i < kRenderBatch; ++i) {
      raster.render(i % raster.ring_size(), i, camera);
      auto px = raster.pixels(i % raster.ring_size());
      std::copy(px.begin(), px.end(), out.begin());
    }
  }
  state.counters["frames/s"] = rate(kRenderBatch);
}

// As `render --out video.mp4` runs: frames converted to yuv420p on the GPU, the mark patched
// in, piped to libx264.
render::RenderJob video_job() {
  render::RenderJob job;  // 1080x1080, 4x MSAA, fitting camera
  job.mark = true;
  job.yuv420 = true;
  return job;
}

render::VideoSettings video_settings() {
  render::VideoSettings settings;
  settings.yuv420_input = true;
  return settings;
}

void run_end_to_end(benchmark::State& state, Framing framing) {
  for (auto _ : state) {
    render::VideoWriter video(scratch_video(), video_settings());
    render::render_motion(device(), render_model(), motion(framing), video_job(),
                          [&](int64_t, std::span<const std::byte> px) { video.write(px); });
    video.finish();
  }
  std::filesystem::remove(scratch_video());
  state.counters["frames/s"] = rate(kVideoFrames);
}

void run_encode_only(benchmark::State& state, Framing framing) {
  // The same (yuv420p) frames, rendered once beforehand, then only encoded.
  std::vector<std::vector<std::byte>> frames;
  render::render_motion(
      device(), render_model(), motion(framing), video_job(),
      [&](int64_t, std::span<const std::byte> px) { frames.emplace_back(px.begin(), px.end()); });
  for (auto _ : state) {
    render::VideoWriter video(scratch_video(), video_settings());
    for (const auto& f : frames) video.write(f);
    video.finish();
  }
  std::filesystem::remove(scratch_video());
  state.counters["frames/s"] = rate(kVideoFrames);
}

}  // namespace

void register_render_benchmarks() {
  for (uint32_t size : {512u, 1080u}) {
    std::string name = "render/raster/" + std::to_string(size);
    benchmark::RegisterBenchmark(name.c_str(), run_raster, size, Framing::WholeBody)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    std::string side = std::to_string(size);
    add_comparison({"render " + side + "x" + side + " skin+raster+readback", name, "", "frames/s"});
  }
  benchmark::RegisterBenchmark("render/raster/1080/speaker", run_raster, 1080u, Framing::Speaker)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  add_comparison({"render 1080x1080 skin+raster+readback, speaker framing",
                  "render/raster/1080/speaker", "", "frames/s"});
  for (Framing framing : {Framing::WholeBody, Framing::Speaker}) {
    std::string suffix = framing == Framing::Speaker ? "/speaker" : "";
    std::string ours = "render/end_to_end/1080" + suffix;
    std::string x264 = "render/libx264_only/1080" + suffix;
    benchmark::RegisterBenchmark(ours.c_str(), run_end_to_end, framing)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(2);
    benchmark::RegisterBenchmark(x264.c_str(), run_encode_only, framing)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(2);
    add_comparison({std::string("render 1080x1080 end to end vs x264") +
                        (framing == Framing::Speaker ? ", speaker framing" : ""),
                    ours, x264, "frames/s"});
  }
}

}  // namespace vkg::bench
