// vkgesture speak: speech (a file, or text spoken by espeak-ng) to a video of the trained
// speaker gesturing with it, in one process (pipeline/speech_video.h): features, recurrent
// generation streamed into GPU skinning and rasterization, libx264 with the speech muxed in;
// marked as generated (the visible mark unless --no-mark, the MP4 tags always).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "audio/decode.h"
#include "audio/write_wav.h"
#include "body/beat2_motion.h"
#include "body/model.h"
#include "body/motion.h"
#include "body/procedural.h"
#include "gesture/gesture_model.h"
#include "interchange/write_export.h"
#include "io/atomic_file.h"
#include "io/error.h"
#include "io/outputs.h"
#include "io/scratch_folder.h"
#include "pipeline/speech_video.h"
#include "runtime/device.h"
#include "speaker/motion_vector.h"
#include "synthetic/espeak.h"
#include "tools/commands.h"
#include "tools/video_size.h"

namespace vkg::cli {
namespace {

namespace fs = std::filesystem;

struct SpeakArgs {
  fs::path weights, audio, out, model, save_speech, save_motion, export_to;
  std::string text, voice = "en-us+m3", size = "1080x1080", camera = "fit", layout = "ours";
  gesture::ImportedFeatures features;
  int words_per_minute = 160;
  double fps = 30;
  uint32_t msaa = 4;
  uint64_t seed = 0;
  bool no_mark = false;
};

void run_speak(const SpeakArgs& a) {
  if (a.audio.empty() == a.text.empty())
    throw InputError("speak: give exactly one of --audio IN.wav and --text \"...\"");
  if (!a.text.empty() && a.text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError("--text: nothing to say (the text is blank)");
  const auto export_format = a.export_to.empty() ? interchange::Format::Glb
                                                 : interchange::format_for(a.export_to, "--export");
  pipeline::SpeechVideoOptions options;
  std::tie(options.width, options.height) = parse_size(a.size);
  options.fps = a.fps;
  options.msaa = a.msaa;
  options.seed = a.seed;
  options.mark = !a.no_mark;
  options.features = a.features;
  try {
    options.camera = render::parse_camera(a.camera);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  // The outputs were checked against the inputs and each other before this ran (main).
  if (!a.audio.empty()) audio::require_speech_sample_rate(a.audio);
  if (!fs::is_regular_file(a.weights))
    throw InputError(a.weights.string() + ": no such checkpoint (--weights; train writes one)");

  const body::Model body =
      a.model.empty() ? body::load_procedural_model() : body::load_model(a.model);
  // The speech espeak-ng makes stays in a private folder until the video is done.
  io::ScratchFolder scratch("vkgesture-speak-");
  fs::path speech = a.audio;
  if (!a.text.empty()) {
    synthetic::Utterance u{a.text, a.voice, a.words_per_minute, 50};
    const audio::Audio spoken = synthetic::speak(u, scratch.path());
    speech = scratch.path() / "speech.wav";
    audio::write_wav(speech, spoken.samples, spoken.sample_rate);
  }

  Device device;
  gesture::GestureModel model(device, a.weights);
  body::Motion motion;
  const pipeline::SpeechVideoTimes times =
      pipeline::make_speech_video(device, model, body, speech, a.out, options,
                                  a.save_motion.empty() && a.export_to.empty() ? nullptr : &motion);
  // The video is in place by now; the motion, its export and the speech kept beside it are written
  // to their temporary files and renamed in together, and if that fails the new video goes too, so
  // the outputs never mix this run's and an earlier one's (nor leave the video without its motion
  // when --save-motion fails).
  try {
    io::Outputs kept;
    if (!a.save_motion.empty())
      body::write_motion_in(body::parse_motion_layout(a.layout, "--layout"),
                            kept.add(a.save_motion, "--save-motion").temp_path(), motion,
                            speaker::hand_mean(model.speaker()),
                            "--save-motion " + a.save_motion.string());
    // A model trained on y-up data (BEAT2) generates y-up motion; ours, the camera's axes.
    if (!a.export_to.empty())
      interchange::write_export(
          kept.add(a.export_to, "--export"), export_format, body, motion,
          {body::world_axes(motion) == body::WorldAxes::Camera ? interchange::Axes::Camera
                                                               : interchange::Axes::YUp,
           "speak --weights " + a.weights.string() +
               (a.text.empty() ? " --audio " + a.audio.string() : std::string(" --text"))});
    if (!a.save_speech.empty() && !a.text.empty())
      fs::copy_file(speech, kept.add(a.save_speech, "--save-speech").temp_path());
    kept.commit();
  } catch (...) {
    std::error_code ignored;
    fs::remove(a.out, ignored);
    throw;
  }
  std::printf(
      "%s: %lld frames of %ux%u at %g fps for %.2f s of speech; features after %.2f s, first "
      "frame encoding after %.2f s (%u of %u windows generated), generation done after %.2f s, "
      "all done in %.2f s (%.1f frames/s)\n",
      a.out.string().c_str(), static_cast<long long>(times.frames), options.width, options.height,
      options.fps, times.speech_seconds, times.features, times.first_frame,
      times.windows_at_first_frame, times.windows, times.generation, times.total,
      times.frames_per_second());
}

}  // namespace

void add_speak(CLI::App& app) {
  auto a = std::make_shared<SpeakArgs>();
  auto* cmd = app.add_subcommand(
      "speak", "Speech or text to a video of the trained speaker gesturing (marked as generated)");
  cmd->add_option("--weights", a->weights, "Checkpoint .safetensors from train")->required();
  cmd->add_option("--audio", a->audio, "Speech (WAV, FLAC, ...)");
  cmd->add_option("--text", a->text, "Text to speak with espeak-ng instead of --audio");
  auto* features = cmd->add_option(
      "--features", a->features.path,
      "Imported features .npy [T,29] of the speech, for a model trained on them (the speech "
      "is still the sound)");
  cmd->add_option("--feature-fps", a->features.rate,
                  "Frame rate of --features (30: as `features` writes them; DeepSpeech: 50)")
      ->check(CLI::Range(1.0, 10000.0))
      ->needs(features)
      ->capture_default_str();
  cmd->add_option("--voice", a->voice, "espeak-ng voice for --text")->capture_default_str();
  cmd->add_option("--words-per-minute", a->words_per_minute, "Speaking rate for --text")
      ->check(CLI::Range(80, 450))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Video .mp4 (H.264 + AAC speech)")->required();
  cmd->add_option("--model", a->model,
                  "SMPL-X body model .npz to render (default: the procedural one)");
  cmd->add_option("--seed", a->seed, "Chooses the training frame generation starts from")
      ->capture_default_str();
  cmd->add_option("--size", a->size, "WIDTHxHEIGHT (even)")->capture_default_str();
  cmd->add_option("--fps", a->fps, "Video frames per second (the motion is 30 fps)")
      ->check(CLI::Range(1.0, 240.0))
      ->capture_default_str();
  cmd->add_option("--msaa", a->msaa, "Samples per pixel")
      ->check(CLI::IsMember({1u, 2u, 4u, 8u}))
      ->capture_default_str();
  cmd->add_option("--camera", a->camera, "fit (the fitting camera) | framing | orbit")
      ->capture_default_str();
  cmd->add_option("--save-speech", a->save_speech, "Also keep the speech --text made (.wav)");
  cmd->add_option("--save-motion", a->save_motion, "Also write the generated motion (.npz)");
  cmd->add_option("--layout", a->layout,
                  "--save-motion's layout: ours (docs/formats.md) or beat2 (BEAT2's "
                  "smplxflame_30 files: y-up, relative hands, 300 betas, 100 expressions)")
      ->check(CLI::IsMember({"ours", "beat2"}))
      ->capture_default_str();
  cmd->add_option("--export", a->export_to,
                  "Also export the generated motion on the body (.glb, .gltf or .bvh, as export)");
  cmd->add_flag("--no-mark", a->no_mark,
                "Omit the visible 'generated' mark (disclosing synthetic content is then the "
                "user's responsibility)");
  cmd->callback([a] { run_speak(*a); });
}

}  // namespace vkg::cli
