// vkgesture train-step: one reconstruction step on a given batch, for parity checks of
// training against another framework: training-mode BatchNorm, loss = mean |y - target|
// over all N x 69 x 128 outputs, one SGD or Adam step; writes the updated weights with the
// updated running statistics and num_batches_tracked advanced by one.
#include <cstdio>
#include <filesystem>
#include <string>

#include "gesture/reconstruction_step.h"
#include "gesture/weights.h"
#include "io/error.h"
#include "io/npz.h"
#include "io/outputs.h"
#include "io/safetensors.h"
#include "runtime/device.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct TrainStepArgs {
  std::filesystem::path weights, batch, out;
  std::string optimizer = "adam";
  double lr = 1e-4;
};

std::vector<float> read_member(const io::NpzReader& npz, const std::string& key,
                               const std::vector<size_t>& shape) {
  return io::finite_floats(npz.read(key), shape, npz.where(key));
}

void run_train_step(const TrainStepArgs& args) {
  io::Outputs outputs({args.weights, args.batch});
  io::AtomicFile& out = outputs.add(args.out, "--out");
  io::SafeTensors file = io::read_safetensors(args.weights);
  gesture::Audio2GesturesConfig config = gesture::weights_config(file, args.weights.string());
  io::NpzReader npz(args.batch);
  io::Array features_array = npz.read("features");
  if (features_array.shape.size() != 3 || features_array.shape[0] == 0)
    throw InputError(npz.where("features") + ": expected shape [N, 128, 29] with N >= 1, got " +
                     io::shape_string(features_array.shape));
  const size_t n = features_array.shape[0];
  std::vector<float> features = read_member(npz, "features", {n, config.frames, config.features});
  std::vector<float> pose = read_member(npz, "initial_pose", {n, config.pose()});
  std::vector<float> target = read_member(npz, "target", {n, config.outputs(), config.frames});

  gesture::ReconstructionOptions options;
  if (args.optimizer == "adam") {
    options.optimizer = gesture::OptimizerKind::Adam;
    options.adam.lr = args.lr;
  } else {
    options.optimizer = gesture::OptimizerKind::Sgd;
    options.sgd.lr = args.lr;
  }

  Device device;
  nn::ParameterStore store;
  gesture::Audio2Gestures net(store, config);
  store.allocate(device, 0);
  int64_t batches = gesture::load_generator_weights(file, store, args.weights.string());
  gesture::ReconstructionStep step(device, net, store, uint32_t(n), options);
  double loss = step.run(features, pose, target);
  io::SafeTensors updated = gesture::generator_state_dict(store, batches + 1);
  for (const io::SafeTensor& t : updated.tensors)
    if (t.dtype == "F32") io::read_f32(t, t.shape, "the updated weights (the step diverged)");
  io::write_safetensors(out, updated);
  outputs.commit();
  std::printf("%s: one %s step (lr %g) on %zu windows, loss %.6f before the update\n",
              args.out.string().c_str(), args.optimizer.c_str(), args.lr, n, loss);
}

}  // namespace

void add_train_step(CLI::App& app) {
  auto args = std::make_shared<TrainStepArgs>();
  auto* cmd = app.add_subcommand(
      "train-step", "One reconstruction training step on a given batch, for parity checks");
  cmd->add_option("--weights", args->weights, "Generator weights (.safetensors state dict)")
      ->required();
  cmd->add_option("--batch", args->batch,
                  ".npz with features [N,128,29], initial_pose [N,59], target [N,69,128]")
      ->required();
  cmd->add_option("--optimizer", args->optimizer, "sgd or adam (betas 0.9, 0.999, eps 1e-8)")
      ->check(CLI::IsMember({"sgd", "adam"}))
      ->capture_default_str();
  cmd->add_option("--lr", args->lr, "Learning rate")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Updated weights .safetensors")->required();
  cmd->callback([args] { run_train_step(*args); });
}

}  // namespace vkg::cli
