// `speak` end to end at 1080x1080 for 60 s of speech: features, generation, skinning,
// raster (4x MSAA), yuv420p on the GPU, the mark and libx264 with the speech muxed, against
// real time (30 frames/s: a video made faster than it plays), the seconds until the first
// frame goes to the encoder (generation streams: that is after the first window, not the
// whole speech) and until the last window is generated. The checkpoint is an untrained full-width
// network of a small synthetic speaker (the arithmetic does not depend on the weights); the speech
// is that speaker's clips tiled to 60 s.
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "audio/decode.h"
#include "audio/write_wav.h"
#include "body/procedural.h"
#include "gesture/gesture_model.h"
#include "gesture/trainer.h"
#include "pipeline/speech_video.h"
#include "speaker/dataset.h"
#include "synthetic/synthetic.h"
#include "tools/bench/bench.h"

namespace vkg::bench {
namespace {

namespace fs = std::filesystem;

struct SpeakInputs {
  fs::path dir, weights, speech;
  body::Model body = body::load_procedural_model();
  SpeakInputs()
      : dir(fs::temp_directory_path() / ("vkgesture-bench-speak-" + std::to_string(getpid()))) {
    fs::remove_all(dir);
    synthetic::SpeakerOptions options;
    options.out = dir / "speaker";
    options.minutes = 0.3;
    const auto summary = synthetic::make_speaker(options);
    const speaker::Dataset data = speaker::Dataset::load(options.out, body);
    weights = dir / "untrained.safetensors";
    gesture::Trainer(device(), data, body, {}).save(weights);
    std::vector<float> samples;
    int rate = 0;
    while (samples.size() < size_t(60 * std::max(rate, 1)))
      for (const auto& clip : summary.clips) {
        const audio::Audio a = audio::decode(options.out / (clip.name + ".wav"));
        rate = a.sample_rate;
        samples.insert(samples.end(), a.samples.begin(), a.samples.end());
      }
    samples.resize(size_t(60 * rate));
    speech = dir / "speech.wav";
    audio::write_wav(speech, samples, rate);
  }
  ~SpeakInputs() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

void run_speak(benchmark::State& state) {
  const SpeakInputs in;
  gesture::GestureModel model(device(), in.weights);
  pipeline::SpeechVideoTimes times;
  for (auto _ : state)
    times =
        pipeline::make_speech_video(device(), model, in.body, in.speech, in.dir / "speak.mp4", {});
  state.counters["frames/s"] = rate(double(times.frames));
  state.counters["features s"] = times.features;
  state.counters["first frame s"] = times.first_frame;
  state.counters["generation done s"] = times.generation;
  state.counters["windows at first frame"] = times.windows_at_first_frame;
  state.counters["windows"] = times.windows;
}

}  // namespace

void register_speak_benchmarks() {
  benchmark::RegisterBenchmark("speak/end_to_end/1080/60s", run_speak)
      ->Unit(benchmark::kSecond)
      ->UseRealTime()
      ->Iterations(1);
  add_comparison({"speak 1080x1080, 60 s of speech", "speak/end_to_end/1080/60s", "", "frames/s",
                  30.0, "real time"});
  add_comparison(
      {"speak: first frame to the encoder (s)", "speak/end_to_end/1080/60s", "", "first frame s"});
  add_comparison(
      {"speak: last window generated (s)", "speak/end_to_end/1080/60s", "", "generation done s"});
}

}  // namespace vkg::bench
