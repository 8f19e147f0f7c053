#include "pipeline/speech_video.h"

#include <chrono>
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

using Clock = std::chrono::steady_clock;

double since(Clock::time_point begin) {
  return std::chrono::duration<double>(Clock::now() - begin).count();
}

}  // namespace

body::Motion generate_motion(nn::GestureModel& model, const std::filesystem::path& speech,
                             uint64_t seed, SpeechVideoTimes* times) {
  const auto begin = Clock::now();
  const audio::Audio samples = audio::decode(speech);
  const audio::FeatureTrack track = audio::speech_features(samples, {}, speech.string());
  if (track.frames() == 0)
    throw InputError(speech.string() + ": shorter than half a video frame; nothing to say");
  const double features = since(begin);
  body::Motion motion = model.generate(track, model.initial_pose(seed));
  if (times) {
    times->speech_seconds = samples.duration();
    times->features = features;
    times->generation = since(begin);
  }
  return motion;
}

void render_speech_video(Device& device, const body::Model& body, const body::Motion& motion,
                         const std::filesystem::path& speech, const std::filesystem::path& out,
                         const SpeechVideoOptions& options, SpeechVideoTimes* times) {
  const auto begin = Clock::now();
  const audio::Audio samples = audio::decode(speech);
  render::RenderJob job;
  job.raster.width = options.width;
  job.raster.height = options.height;
  job.raster.msaa = options.msaa;
  job.camera = options.camera;
  job.fps = options.fps;
  job.mark = options.mark;
  // Converted on the GPU where the size allows: 1.5 bytes a pixel to pipe, not 4.
  job.yuv420 = render::gpu_yuv420_size(options.width, options.height);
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
  double first_frame = 0;
  render::render_motion(device, body, motion, job, [&](int64_t t, std::span<const std::byte> px) {
    video->write(px);
    if (t == 0) first_frame = since(begin);
  });
  video->finish();
  if (times) {
    times->frames = video->frames_written();
    times->first_frame = first_frame;
    times->total = since(begin);
  }
}

SpeechVideoTimes make_speech_video(Device& device, nn::GestureModel& model, const body::Model& body,
                                   const std::filesystem::path& speech,
                                   const std::filesystem::path& out,
                                   const SpeechVideoOptions& options) {
  SpeechVideoTimes times, render_times;
  const body::Motion motion = generate_motion(model, speech, options.seed, &times);
  render_speech_video(device, body, motion, speech, out, options, &render_times);
  times.frames = render_times.frames;
  times.first_frame = times.generation + render_times.first_frame;
  times.total = times.generation + render_times.total;
  return times;
}

}  // namespace vkg::pipeline
