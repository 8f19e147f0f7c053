// vkgesture skin: posed vertices [T,V,3] and the 127 joints [T,127,3] of a motion, on the
// GPU (render/skinning.h) or with the CPU reference (body/lbs.h, --cpu).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "body/lbs.h"
#include "body/model.h"
#include "body/motion.h"
#include "io/npy.h"
#include "render/skinning.h"
#include "runtime/device.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct Options {
  std::string model, motion, out, joints;
  bool cpu = false;
  uint32_t batch = 128;
  int num_betas = -1;  // -1: as many as both the model file and the motion have
  int num_expressions = -1;
  std::string hands;  // empty: the motion file's hands_convention, else absolute
};

void run(const Options& o) {
  body::MotionReadOptions read_options;
  if (!o.hands.empty()) read_options.hands = body::parse_hand_convention(o.hands, "--hands");
  // The model's header, then the motion, then the model's arrays: cheap checks first.
  body::ShapeColumns columns = body::shape_columns(o.model);
  body::Motion motion = body::read_motion(o.motion, read_options);
  body::CoefficientChoice coefficients =
      body::choose_coefficients(columns, motion, o.num_betas, o.num_expressions);
  body::Model model = body::load_model(o.model, {coefficients.betas, coefficients.expression});
  for (const auto& note : coefficients.notes) std::printf("note: %s\n", note.c_str());
  const size_t T = size_t(motion.frames), V = size_t(model.num_vertices);
  std::vector<body::FrameParams<double>> frames;
  for (int t = 0; t < motion.frames; ++t) frames.push_back(motion.frame(model, t));

  std::vector<float> vertices, joints;
  vertices.reserve(T * V * 3);
  joints.reserve(T * body::kAllJoints * 3);
  auto start = std::chrono::steady_clock::now();
  if (o.cpu) {
    for (const auto& f : frames) {
      body::Posed<double> posed = body::lbs(model, f);
      vertices.insert(vertices.end(), posed.vertices.begin(), posed.vertices.end());
      joints.insert(joints.end(), posed.joints.begin(), posed.joints.end());
    }
  } else {
    Device device;
    render::GpuSkinning gpu(device, model, std::min<uint32_t>(o.batch, uint32_t(T)));
    for (size_t first = 0; first < T; first += gpu.max_batch()) {
      uint32_t count = uint32_t(std::min<size_t>(gpu.max_batch(), T - first));
      gpu.skin(std::span(frames).subspan(first, count));
      auto v = gpu.download_positions(count), j = gpu.download_joints(count);
      vertices.insert(vertices.end(), v.begin(), v.end());
      joints.insert(joints.end(), j.begin(), j.end());
    }
  }
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  io::write_npy(o.out, io::make_array(std::span<const float>(vertices), {T, V, 3}));
  if (!o.joints.empty())
    io::write_npy(o.joints,
                  io::make_array(std::span<const float>(joints), {T, size_t(body::kAllJoints), 3}));
  std::printf("skinned %zu frames x %zu vertices on the %s in %.2f s -> %s%s%s\n", T, V,
              o.cpu ? "CPU (reference)" : "GPU", seconds, o.out.c_str(),
              o.joints.empty() ? "" : ", ", o.joints.c_str());
}

}  // namespace

void add_skin(CLI::App& app) {
  auto* cmd = app.add_subcommand("skin", "Pose a body model with a motion: vertices and joints");
  auto o = std::make_shared<Options>();
  cmd->add_option("--model", o->model, "SMPL-X-layout body model .npz")->required();
  cmd->add_option("--motion", o->motion, "Motion .npz (poses, trans, betas, expressions)")
      ->required();
  cmd->add_option("--out", o->out, "Posed vertices .npy, float32 [T, V, 3]")->required();
  cmd->add_option("--joints", o->joints, "Posed joints .npy, float32 [T, 127, 3]");
  cmd->add_flag("--cpu", o->cpu, "Use the CPU reference instead of the GPU");
  cmd->add_option("--batch", o->batch, "Frames per GPU batch")->check(CLI::Range(1u, 4096u));
  cmd->add_option("--num-betas", o->num_betas,
                  "Shape coefficients to use (default: as many as model and motion both have)")
      ->check(CLI::Range(0, 300));
  cmd->add_option("--num-expressions", o->num_expressions,
                  "Expression coefficients to use (default: as many as both have)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--hands", o->hands,
                  "Hand rotations in the motion: absolute (AMASS, ours) or relative to the mean "
                  "hand (BEAT2); default: the file's hands_convention key, else absolute")
      ->check(CLI::IsMember({"absolute", "relative"}));
  cmd->callback([o] { run(*o); });
}

}  // namespace vkg::cli
