// vkgesture generate: speech in, a motion .npz out (AMASS/BEAT2 layout, exactly the audio's
// frame count at 30 fps): features normalised with the speaker's statistics, recurrent
// generation with Eq. 2 smoothing, decoded through the speaker's bases and constants.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "audio/features.h"
#include "body/motion.h"
#include "io/error.h"
#include "io/npy.h"
#include "io/outputs.h"
#include "io/safetensors.h"
#include "nn/checkpoint.h"
#include "nn/generate.h"
#include "nn/weights.h"
#include "runtime/device.h"
#include "speaker/parameters.h"
#include "speaker/speaker_model.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct GenerateArgs {
  std::filesystem::path weights, audio, out, initial_pose;
  uint64_t seed = 0;
  bool no_smooth = false;
};

std::vector<float> initial_pose(const GenerateArgs& args, const io::SafeTensors& file,
                                uint32_t size) {
  const std::string where = args.weights.string();
  if (!args.initial_pose.empty()) {
    return io::finite_floats(io::read_npy(args.initial_pose), {size}, args.initial_pose.string());
  }
  nlohmann::json poses;
  try {
    poses = nlohmann::json::parse(nn::metadata(file, "vkgesture.initial_poses", where));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": __metadata__ 'vkgesture.initial_poses' is not JSON: " + e.what());
  }
  if (!poses.is_array() || poses.empty())
    throw InputError(where + ": __metadata__ 'vkgesture.initial_poses' holds no pose");
  const nlohmann::json& chosen = poses[args.seed % poses.size()];
  if (!chosen.is_array() || chosen.size() != size)
    throw InputError(where + ": an initial pose of 'vkgesture.initial_poses' is not " +
                     std::to_string(size) + " numbers");
  return chosen.get<std::vector<float>>();
}

void run(const GenerateArgs& args) {
  io::Outputs outputs({args.weights, args.audio});
  io::AtomicFile& out = outputs.add(args.out, "--out");
  const auto begin = std::chrono::steady_clock::now();
  io::SafeTensors file = io::read_safetensors(args.weights);
  const std::string where = args.weights.string();
  nn::Audio2GesturesConfig config = nn::weights_config(file, where);
  speaker::SpeakerModel speaker =
      speaker::SpeakerModel::from_json(nn::metadata(file, "vkgesture.speaker", where), where);
  if (speaker.layout.size() != int(config.outputs()))
    throw InputError(where + ": the speaker model's " + std::to_string(speaker.layout.size()) +
                     " parameters do not match the network's " + std::to_string(config.outputs()));
  std::vector<float> pose = initial_pose(args, file, config.pose());

  audio::FeatureTrack track = audio::speech_features(args.audio, {});
  const uint32_t frames = uint32_t(track.frames());
  if (frames == 0) throw InputError(args.audio.string() + ": shorter than half a video frame");
  std::vector<double> raw(track.values.begin(), track.values.end());
  std::vector<float> features(raw.size());
  speaker.features.normalize(raw, features);

  Device device;
  nn::ParameterStore store;
  nn::Audio2Gestures net(store, config);
  store.allocate(device, 0);
  nn::load_generator_weights(file, store, where);
  nn::GenerateOptions options;
  options.smooth = !args.no_smooth;
  nn::Generator generator(device, net, store, options);
  nn::Generated g = generator.run(features, frames, pose);
  io::require_finite(g.values, "generated parameters (the weights overflow)");

  body::Motion motion = speaker::decode_normalised(speaker, g.values);
  body::write_motion(out.temp_path(), motion);
  outputs.commit();
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::printf("%s: %u frames (%.2f s of speech at 30 fps), %zu windows%s, %.2f s\n",
              args.out.string().c_str(), frames, frames / 30.0, g.window_starts.size(),
              args.no_smooth ? "" : ", smoothed", seconds);
}

}  // namespace

void add_generate(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  auto* cmd = app.add_subcommand("generate", "Speech to a motion .npz with a trained model");
  cmd->add_option("--weights", args->weights, "Checkpoint .safetensors from train")->required();
  cmd->add_option("--audio", args->audio, "Speech (WAV, FLAC, ...)")->required();
  cmd->add_option("--out", args->out, "Motion .npz (AMASS/BEAT2 layout)")->required();
  cmd->add_option("--seed", args->seed, "Chooses the training frame the first window starts from")
      ->capture_default_str();
  cmd->add_option("--initial-pose", args->initial_pose,
                  "Normalised initial pose .npy [59] (62 standing) instead of a training frame");
  cmd->add_flag("--no-smooth", args->no_smooth, "Leave the window seams unsmoothed (seed Eq. 2)");
  cmd->callback([args] { run(*args); });
}

}  // namespace vkg::cli
