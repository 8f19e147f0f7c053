#include "pipeline/speech_video.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>

#include "audio/clock.h"
#include "audio/decode.h"
#include "audio/features.h"
#include "io/error.h"
#include "render/video.h"
#include "render/yuv420.h"

namespace vkg::pipeline {
namespace {

using VideoClock = std::chrono::steady_clock;

double seconds_since(VideoClock::time_point begin) {
  return std::chrono::duration<double>(VideoClock::now() - begin).count();
}

// Frames of `motion` (growing through `extend` when given) with `samples` (decoded from
// `speech`) as soundtrack and clock into `out`; times from `begin`, the generated-window
// count at the first frame from `windows` (read on the encoding thread).
void encode_video(Device& device, const body::Model& body, const body::Motion& motion,
                  const std::function<bool()>& extend, const audio::Audio& samples,
                  const std::filesystem::path& speech, const std::filesystem::path& out,
                  const SpeechVideoOptions& options, VideoClock::time_point begin,
                  const std::atomic<uint32_t>* windows, SpeechVideoTimes& times) {
  render::RenderJob job;
  job.raster.width = options.width;
  job.raster.height = options.height;
  job.raster.msaa = options.msaa;
  job.camera = options.camera;
  job.fps = options.fps;
  job.mark = options.mark;
  // Converted on the GPU where the size allows: 1.5 bytes a pixel to pipe, not 4.
  job.yuv420 = render::gpu_yuv420_size(device.info(), options.width, options.height);
  // The speech is the clock: the video covers it to the frame.
  job.frames =
      audio::Clock(options.fps, samples.sample_rate, int64_t(samples.samples.size())).frames();
  if (job.frames == 0)
    throw InputError(speech.string() + ": shorter than half a frame at " +
                     std::to_string(options.fps) + " fps; nothing to render");

  render::VideoSettings settings;
  settings.width = options.width;
  settings.height = options.height;
  settings.fps = options.fps;
  settings.audio = speech;
  settings.yuv420_input = job.yuv420;
  std::unique_ptr<render::VideoWriter> video;
  try {
    video = std::make_unique<render::VideoWriter>(out, settings);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--size: ") + e.what());
  }
  render::render_motion(
      device, body, motion, job,
      [&](int64_t t, std::span<const std::byte> px) {
        video->write(px);
        if (t == 0) {
          times.first_frame = seconds_since(begin);
          if (windows) times.windows_at_first_frame = windows->load();
        }
      },
      extend);
  video->finish();
  times.frames = video->frames_written();
  times.total = seconds_since(begin);
}

audio::FeatureTrack speech_track(const audio::Audio& samples, const std::filesystem::path& speech) {
  audio::FeatureTrack track = audio::speech_features(samples, {}, speech.string());
  if (track.frames() == 0)
    throw InputError(speech.string() + ": shorter than half a video frame; nothing to say");
  return track;
}

// The features generation runs on: the speech's own, or those imported for it, which must
// cover the speech (the motion is held at its last frame for the one or two it may lack).
audio::FeatureTrack generation_track(const audio::Audio& samples,
                                     const std::filesystem::path& speech,
                                     const gesture::ImportedFeatures& imported) {
  if (!imported.given()) return speech_track(samples, speech);
  audio::FeatureTrack track = gesture::read_imported_features(imported);
  const int64_t speech_frames =
      audio::Clock(speaker::kFrameRate, samples.sample_rate, int64_t(samples.samples.size()))
          .frames();
  gesture::require_speech_length(track, imported, speech_frames, speech.string());
  return track;
}

}  // namespace

body::Motion generate_motion(gesture::GestureModel& model, const std::filesystem::path& speech,
                             uint64_t seed, SpeechVideoTimes* times) {
  gesture::require_feature_source(model, {});
  const auto begin = VideoClock::now();
  const audio::Audio samples = audio::decode(speech);
  const audio::FeatureTrack track = speech_track(samples, speech);
  const double features = seconds_since(begin);
  body::Motion motion = model.generate(track, model.initial_pose(seed));
  if (times) {
    times->speech_seconds = samples.duration();
    times->features = features;
    times->generation = seconds_since(begin);
  }
  return motion;
}

void render_speech_video(Device& device, const body::Model& body, const body::Motion& motion,
                         const std::filesystem::path& speech, const std::filesystem::path& out,
                         const SpeechVideoOptions& options, SpeechVideoTimes* times) {
  SpeechVideoTimes unused;
  encode_video(device, body, motion, {}, audio::decode(speech), speech, out, options,
               VideoClock::now(), nullptr, times ? *times : unused);
}

SpeechVideoTimes make_speech_video(Device& device, gesture::GestureModel& model,
                                   const body::Model& body, const std::filesystem::path& speech,
                                   const std::filesystem::path& out,
                                   const SpeechVideoOptions& options, body::Motion* motion) {
  gesture::require_feature_source(model, options.features);
  const auto begin = VideoClock::now();
  SpeechVideoTimes times;
  const audio::Audio samples = audio::decode(speech);
  times.speech_seconds = samples.duration();
  const audio::FeatureTrack track = generation_track(samples, speech, options.features);
  times.features = seconds_since(begin);
  gesture::MotionStream stream = model.stream(track, model.initial_pose(options.seed));
  times.windows = stream.windows();
  // Written on this thread, read on the encoding one.
  std::atomic<uint32_t> windows{0};
  auto extend = [&] {
    stream.next();
    windows = stream.windows_decoded();
    if (!stream.complete()) return true;
    if (times.generation == 0) times.generation = seconds_since(begin);
    return false;
  };
  encode_video(device, body, stream.motion(), extend, samples, speech, out, options, begin,
               &windows, times);
  // The video's last frame may need fewer motion frames than the speech has.
  while (extend()) {
  }
  times.total = seconds_since(begin);
  if (motion) *motion = stream.take();
  return times;
}

}  // namespace vkg::pipeline
