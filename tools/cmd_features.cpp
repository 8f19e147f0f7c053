// vkgesture features: the network's speech input, 29 values per video frame, as .npy.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "audio/decode.h"
#include "audio/features.h"
#include "audio/import.h"
#include "io/error.h"
#include "io/npy.h"
#include "io/outputs.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct FeaturesArgs {
  std::filesystem::path input;
  std::filesystem::path output;
  double fps = 30;
  double feature_fps = 0;  // 0: not given
  bool normalize = false;
};

bool is_npy(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".npy";
}

constexpr int kMinSampleRate = audio::kMinSpeechSampleRate;
constexpr int kMaxSampleRate = audio::kMaxSpeechSampleRate;
// Longer than any speech recording (about four days at 30 fps): a rate or length gone wrong.
constexpr double kMaxVideoFrames = 1e7;

void require_plausible_length(const std::filesystem::path& input, double duration, double fps) {
  if (duration * fps > kMaxVideoFrames) {
    char text[160];
    std::snprintf(text, sizeof text, ": %.4g s at %g fps is %.4g video frames, more than %.0f",
                  duration, fps, duration * fps, kMaxVideoFrames);
    throw InputError(input.string() + text);
  }
}

[[noreturn]] void too_short(const std::filesystem::path& input, double duration, double fps) {
  char text[120];
  std::snprintf(text, sizeof text, ": %.3f s is shorter than half a frame at %g fps", duration,
                fps);
  throw InputError(input.string() + text);
}

// Checks that need only the header, before the audio is decoded and analysed.
void check_audio_header(const std::filesystem::path& input, double fps) {
  audio::AudioInfo info = audio::probe(input);
  if (info.sample_rate < kMinSampleRate || info.sample_rate > kMaxSampleRate)
    throw InputError(input.string() + ": sample rate " + std::to_string(info.sample_rate) +
                     " Hz; speech features need " + std::to_string(kMinSampleRate) + " to " +
                     std::to_string(kMaxSampleRate) + " Hz");
  if (info.frames >= 0) {
    double duration = double(info.frames) / info.sample_rate;
    if (std::llround(duration * fps) == 0) too_short(input, duration, fps);
    require_plausible_length(input, duration, fps);
  }
}

void require_finite_features(const audio::FeatureTrack& track) {
  for (size_t i = 0; i < track.values.size(); ++i)
    if (!std::isfinite(track.values[i]))
      throw std::runtime_error("internal failure: non-finite feature at frame " +
                               std::to_string(i / audio::kFeatureDims) + " (nothing was written)");
}

std::string statistics(const audio::FeatureTrack& track) {
  double sum = 0, sum_sq = 0, lo = INFINITY, hi = -INFINITY;
  for (float v : track.values) {
    sum += v;
    sum_sq += double{v} * v;
    lo = std::min<double>(lo, v);
    hi = std::max<double>(hi, v);
  }
  const double n = static_cast<double>(track.values.size());
  const double mean = sum / n;
  char text[160];
  std::snprintf(text, sizeof text, "mean %.3f, std %.3f, range [%.3f, %.3f]", mean,
                std::sqrt(std::max(0.0, sum_sq / n - mean * mean)), lo, hi);
  return text;
}

void run_features(const FeaturesArgs& args) {
  io::Outputs outputs({args.input});
  io::AtomicFile& out = outputs.add(args.output, "--out");
  audio::FeatureOptions options{args.fps, args.normalize};
  audio::FeatureTrack track;
  std::string source;
  double duration = 0;
  if (is_npy(args.input)) {
    if (args.feature_fps == 0)
      throw InputError(args.input.string() +
                       ": give --feature-fps, the frame rate of the imported features");
    audio::FeatureTrack imported = audio::read_feature_file(args.input, args.feature_fps);
    duration = static_cast<double>(imported.frames()) / args.feature_fps;
    require_plausible_length(args.input, duration, args.fps);
    track = audio::to_video_rate(std::move(imported), options);
    char text[80];
    std::snprintf(text, sizeof text, "imported at %g fps", args.feature_fps);
    source = text;
  } else {
    if (args.feature_fps != 0)
      throw InputError("--feature-fps applies to imported .npy features, not to audio (" +
                       args.input.string() + ")");
    check_audio_header(args.input, args.fps);
    audio::Audio decoded = audio::decode(args.input);
    track = audio::speech_features(decoded, options, args.input.string());
    duration = decoded.duration();
    char text[80];
    std::snprintf(text, sizeof text, "%d Hz, %d channel%s", decoded.sample_rate, decoded.channels,
                  decoded.channels == 1 ? "" : "s");
    source = text;
  }
  if (track.frames() == 0) too_short(args.input, duration, args.fps);
  require_finite_features(track);
  io::write_npy(out, io::make_array(std::span<const float>(track.values),
                                    {track.frames(), audio::kFeatureDims}));
  outputs.commit();
  std::printf("%s: %zu frames at %g fps, %.3f s (%s)%s, %s\n", args.output.string().c_str(),
              track.frames(), args.fps, duration, source.c_str(),
              args.normalize ? ", normalised" : "", statistics(track).c_str());
}

}  // namespace

void add_features(CLI::App& app) {
  auto args = std::make_shared<FeaturesArgs>();
  auto* cmd = app.add_subcommand(
      "features", "Speech features for the network: 29 values per video frame, as .npy [T,29]");
  cmd->add_option("input", args->input,
                  "Speech audio (WAV, FLAC, OGG, ...) or .npy [T,29] features to import")
      ->required();
  cmd->add_option("--out", args->output, "Output .npy (float32 [frames, 29])")->required();
  cmd->add_option("--fps", args->fps, "Video frame rate; a clip of d seconds gets round(d*fps)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_flag("--normalize", args->normalize, "Per-utterance mean/variance normalisation");
  cmd->add_option("--feature-fps", args->feature_fps,
                  "Frame rate of imported .npy features (DeepSpeech: 50)")
      ->check(CLI::Range(1.0, 10000.0));
  cmd->callback([args] { run_features(*args); });
}

}  // namespace vkg::cli
