// vkgesture skin: posed vertices [T,V,3] and the 127 joints [T,127,3] of a motion, on the
// GPU (render/skinning.h) or with the CPU reference (body/lbs.h, --cpu).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "body/lbs.h"
#include "body/model.h"
#include "body/motion.h"
#include "io/npy.h"
#include "io/outputs.h"
#include "render/skinning.h"
#include "runtime/device.h"
#include "tools/commands.h"
#include "tools/shaped_motion.h"

namespace vkg::cli {
namespace {

struct SkinOptions {
  ShapedMotionOptions input;
  std::string out, joints;
  bool cpu = false;
  uint32_t batch = 128;
};

// Refuses to write what no input should produce: a non-finite value means our own failure.
void require_finite_output(std::span<const float> values, const char* what, size_t first_frame) {
  for (float v : values)
    if (!std::isfinite(v))
      throw std::runtime_error(std::string("internal failure: non-finite ") + what +
                               " from frame " + std::to_string(first_frame) +
                               " on (nothing was written)");
}

void run_skin(const SkinOptions& o) {
  // Every output location is checked before any work, and nothing is renamed into place
  // unless every output was written.
  io::Outputs outputs({o.input.model, o.input.motion});
  io::AtomicFile& vertices_file = outputs.add(o.out, "--out");
  io::AtomicFile* joints_file = o.joints.empty() ? nullptr : &outputs.add(o.joints, "--joints");
  const auto [motion, model] = read_shaped_motion(o.input);
  const size_t T = size_t(motion.frames), V = size_t(model.num_vertices);

  // Frames go to the files batch by batch: memory stays bounded by the batch, not the clip.
  io::NpyStreamWriter vertices(vertices_file, "<f4", {T, V, 3});
  std::optional<io::NpyStreamWriter> joints;
  if (joints_file)
    joints.emplace(*joints_file, "<f4", std::vector<size_t>{T, size_t(body::kAllJoints), 3});
  auto emit = [&](std::span<const float> v, std::span<const float> j, size_t first) {
    require_finite_output(v, "vertices", first);
    vertices.append(v);
    if (joints) {
      require_finite_output(j, "joints", first);
      joints->append(j);
    }
  };
  auto start = std::chrono::steady_clock::now();
  if (o.cpu) {
    for (int t = 0; t < motion.frames; ++t) {
      body::Posed<double> posed = body::lbs(model, motion.frame(model, t));
      std::vector<float> v(posed.vertices.begin(), posed.vertices.end());
      std::vector<float> j(posed.joints.begin(), posed.joints.end());
      emit(v, j, size_t(t));
    }
  } else {
    Device device;
    render::GpuSkinning gpu(device, model,
                            std::min<uint32_t>(o.batch, uint32_t(std::min<size_t>(T, 4096))));
    std::vector<body::FrameParams<double>> batch;
    for (size_t first = 0; first < T; first += gpu.max_batch()) {
      uint32_t count = uint32_t(std::min<size_t>(gpu.max_batch(), T - first));
      batch.clear();
      for (uint32_t i = 0; i < count; ++i) batch.push_back(motion.frame(model, int(first + i)));
      gpu.skin(batch);
      emit(gpu.download_positions(count),
           joints ? gpu.download_joints(count) : std::vector<float>{}, first);
    }
  }
  vertices.finish();
  if (joints) joints->finish();
  outputs.commit();
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("skinned %zu frames x %zu vertices on the %s in %.2f s -> %s%s%s\n", T, V,
              o.cpu ? "CPU (reference)" : "GPU", seconds, o.out.c_str(),
              o.joints.empty() ? "" : ", ", o.joints.c_str());
}

}  // namespace

void add_skin(CLI::App& app) {
  auto* cmd = app.add_subcommand("skin", "Pose a body model with a motion: vertices and joints");
  auto o = std::make_shared<SkinOptions>();
  add_shaped_motion_options(*cmd, o->input);
  cmd->add_option("--out", o->out, "Posed vertices .npy, float32 [T, V, 3]")->required();
  cmd->add_option("--joints", o->joints, "Posed joints .npy, float32 [T, 127, 3]");
  cmd->add_flag("--cpu", o->cpu, "Use the CPU reference instead of the GPU");
  cmd->add_option("--batch", o->batch, "Frames per GPU batch")->check(CLI::Range(1u, 4096u));
  cmd->callback([o] { run_skin(*o); });
}

}  // namespace vkg::cli
