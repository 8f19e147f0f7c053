// vkgesture forward: one window through the generator in eval mode, for parity checks
// against another framework. F [128,29] features and P [59] (62 standing) initial pose in
// normalised units in; Y [69,128] (72 standing) = face ‖ body ‖ hands out.
#include <cstdio>
#include <filesystem>
#include <string>

#include "gesture/audio2gestures.h"
#include "gesture/weights.h"
#include "io/error.h"
#include "io/npy.h"
#include "io/outputs.h"
#include "io/safetensors.h"
#include "nn/layers.h"
#include "runtime/device.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct ForwardArgs {
  std::filesystem::path weights, features, pose, out;
};

void run_forward(const ForwardArgs& args) {
  io::Outputs outputs({args.weights, args.features, args.pose});
  io::AtomicFile& out_file = outputs.add(args.out, "--out");
  io::SafeTensors file = io::read_safetensors(args.weights);
  gesture::Audio2GesturesConfig config = gesture::weights_config(file, args.weights.string());
  std::vector<float> features = io::finite_floats(
      io::read_npy(args.features), {config.frames, config.features}, args.features.string());
  std::vector<float> pose =
      io::finite_floats(io::read_npy(args.pose), {config.pose()}, args.pose.string());

  Device device;
  nn::ParameterStore store;
  gesture::Audio2Gestures net(store, config);
  store.allocate(device, 0);
  gesture::load_generator_weights(file, store, args.weights.string());

  Recording rec(device);
  nn::Graph g(rec, nn::Pass::Eval);
  nn::Value x = g.input({1, config.frames, config.features}), p = g.input({1, config.pose()});
  gesture::Audio2Gestures::Output out = net(g, x, p);
  nn::Value y = nn::concat(g, {out.face, out.body, out.hands});
  g.upload(x.tensor, features);
  g.upload(p.tensor, pose);
  rec.submit();
  std::vector<float> values = g.download(y.tensor);
  io::require_finite(values, "forward output (the weights or inputs overflow)");
  io::write_npy(out_file,
                io::make_array(std::span<const float>(values), {config.outputs(), config.frames}));
  outputs.commit();
  std::printf("%s: [%u, %u] = face %u, body %u, hands %u (eval mode, normalised units)\n",
              args.out.string().c_str(), config.outputs(), config.frames, config.face(),
              config.body(), config.hands());
}

}  // namespace

void add_forward(CLI::App& app) {
  auto args = std::make_shared<ForwardArgs>();
  auto* cmd = app.add_subcommand(
      "forward", "One 128-frame window through the generator (eval mode), for parity checks");
  cmd->add_option("--weights", args->weights, "Generator weights (.safetensors state dict)")
      ->required();
  cmd->add_option("--features", args->features, "Normalised features .npy [128, 29]")->required();
  cmd->add_option("--initial-pose", args->pose, "Normalised initial pose .npy [59] (62 standing)")
      ->required();
  cmd->add_option("--out", args->out, "Output .npy [69, 128]: face, body, hands")->required();
  cmd->callback([args] { run_forward(*args); });
}

}  // namespace vkg::cli
