// vkgesture generate: speech (or imported features, for a model trained on them) in, a motion
// .npz out (AMASS/BEAT2 layout, exactly the speech's frame count at 30 fps): features
// normalised with the speaker's statistics, recurrent
// generation with Eq. 2 smoothing and the Savitzky-Golay post-filter, decoded through the speaker's
// bases and constants.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "audio/features.h"
#include "body/beat2_motion.h"
#include "body/motion.h"
#include "gesture/feature_input.h"
#include "gesture/gesture_model.h"
#include "io/error.h"
#include "io/npy.h"
#include "io/outputs.h"
#include "runtime/device.h"
#include "speaker/motion_vector.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct GenerateArgs {
  std::filesystem::path weights, audio, out, initial_pose;
  std::string layout = "ours";
  gesture::ImportedFeatures features;
  uint64_t seed = 0;
  bool no_smooth = false, no_filter = false, running_statistics = false;
};

void run_generate(const GenerateArgs& args) {
  if (args.audio.empty() != args.features.given())
    throw InputError("generate: give exactly one of --audio IN.wav and --features F.npy");
  io::Outputs outputs({args.weights, args.audio, args.features.path});
  io::AtomicFile& out = outputs.add(args.out, "--out");
  const auto begin = std::chrono::steady_clock::now();
  Device device;
  gesture::GestureModel model(device, args.weights);
  gesture::require_feature_source(model, args.features);
  const std::vector<float> pose =
      args.initial_pose.empty()
          ? model.initial_pose(args.seed)
          : io::finite_floats(io::read_npy(args.initial_pose), {model.config().pose()},
                              args.initial_pose.string());
  const audio::FeatureTrack track = args.features.given()
                                        ? gesture::read_imported_features(args.features)
                                        : audio::speech_features(args.audio, {});
  if (track.frames() == 0)
    throw InputError(args.audio.string() + ": shorter than half a video frame");
  const uint32_t frames = uint32_t(track.frames());
  gesture::Generated g = model.generate_normalised(track, pose,
                                                   {.smooth = !args.no_smooth,
                                                    .filter = !args.no_filter,
                                                    .batch_statistics = !args.running_statistics});
  body::Motion motion = speaker::decode_normalised(model.speaker(), g.values);
  body::write_motion_in(body::parse_motion_layout(args.layout, "--layout"), out.temp_path(), motion,
                        speaker::hand_mean(model.speaker()), "--out " + args.out.string());
  outputs.commit();
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::printf("%s: %u frames (%.2f s of speech at 30 fps), %zu windows%s%s, %.2f s\n",
              args.out.string().c_str(), frames, frames / 30.0, g.window_starts.size(),
              args.no_smooth ? "" : ", smoothed", args.no_filter ? "" : ", filtered", seconds);
}

}  // namespace

void add_generate(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  auto* cmd = app.add_subcommand("generate", "Speech to a motion .npz with a trained model");
  cmd->add_option("--weights", args->weights, "Checkpoint .safetensors from train")->required();
  cmd->add_option("--audio", args->audio, "Speech (WAV, FLAC, ...)");
  auto* features = cmd->add_option(
      "--features", args->features.path,
      "Imported speech features .npy [T,29] instead of --audio, for a model trained on them");
  cmd->add_option("--feature-fps", args->features.rate,
                  "Frame rate of --features (30: as `features` writes them; DeepSpeech: 50)")
      ->check(CLI::Range(1.0, 10000.0))
      ->needs(features)
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Motion .npz (AMASS/BEAT2 layout)")->required();
  cmd->add_option("--layout", args->layout,
                  "Motion file layout: ours (docs/formats.md) or beat2 (BEAT2's smplxflame_30 "
                  "files: y-up, relative hands, 300 betas, 100 expressions)")
      ->check(CLI::IsMember({"ours", "beat2"}))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Chooses the training frame the first window starts from")
      ->capture_default_str();
  cmd->add_option("--initial-pose", args->initial_pose,
                  "Normalised initial pose .npy [59] (62 standing) instead of a training frame");
  cmd->add_flag("--no-smooth", args->no_smooth, "Leave the window seams unsmoothed (seed Eq. 2)");
  cmd->add_flag(
      "--no-filter", args->no_filter,
      "Skip the Savitzky-Golay post-filter (window 11, degree 5) of the generated frames");
  cmd->add_flag("--running-statistics", args->running_statistics,
                "Normalise the audio path's BatchNorms by their running statistics (PyTorch's "
                "eval()) instead of the speech's own");
  cmd->callback([args] { run_generate(*args); });
}

}  // namespace vkg::cli
