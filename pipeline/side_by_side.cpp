#include "pipeline/side_by_side.h"

#include <unistd.h>

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "audio/clock.h"
#include "audio/decode.h"
#include "render/pictures.h"
#include "render/render_motion.h"
#include "render/video.h"
#include "render/video_reader.h"

namespace vkg::pipeline {
namespace {

// A label in the top-left corner of a side: dark letters (OpenCV's built-in stroke font, so
// no font files are needed).
void draw_label(render::Picture& frame, uint32_t x0, uint32_t half, const std::string& text) {
  cv::Mat image(int(frame.height), int(frame.width), CV_8UC4, frame.rgba.data());
  const double scale = half / 540.0;
  cv::putText(image, text, {int(x0 + 16 * scale), int(40 * scale)}, cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(40, 40, 40, 255), std::max(1, int(2 * scale)), cv::LINE_AA);
}

// Removes the temporary right-hand video whatever happens.
struct TemporaryFile {
  std::filesystem::path path;
  ~TemporaryFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

}  // namespace

void render_side_by_side(Device& device, const body::Model& body, const body::Motion& left,
                         const body::Motion& right, const std::filesystem::path& speech,
                         const std::filesystem::path& out, const SideBySideOptions& options) {
  const audio::Audio samples = audio::decode(speech);
  render::RenderJob job;
  job.raster.width = job.raster.height = options.half;
  job.raster.msaa = options.msaa;
  job.camera = render::CameraKind::Fit;
  job.frames = audio::Clock(job.fps, samples.sample_rate, int64_t(samples.samples.size())).frames();

  TemporaryFile right_video{out.parent_path() /
                            (".side-right-" + std::to_string(getpid()) + ".mp4")};
  {
    render::VideoSettings settings;
    settings.width = settings.height = options.half;
    render::VideoWriter writer(right_video.path, settings);
    render::render_motion(device, body, right, job,
                          [&](int64_t, std::span<const std::byte> px) { writer.write(px); });
    writer.finish();
  }

  render::VideoReader reader(right_video.path, options.half, options.half, job.fps);
  render::VideoSettings settings;
  settings.width = 2 * options.half;
  settings.height = options.half;
  settings.audio = speech;
  render::VideoWriter writer(out, settings);
  render::Picture frame{settings.width, settings.height,
                        std::vector<std::byte>(size_t(settings.width) * settings.height * 4)};
  const size_t row = size_t(options.half) * 4;
  render::render_motion(device, body, left, job, [&](int64_t, std::span<const std::byte> px) {
    const render::Picture& other = reader.next();
    for (uint32_t y = 0; y < options.half; ++y) {
      std::byte* line = frame.rgba.data() + size_t(y) * 2 * row;
      std::memcpy(line, px.data() + y * row, row);
      std::memcpy(line + row, other.rgba.data() + y * row, row);
    }
    draw_label(frame, 0, options.half, options.left_label);
    draw_label(frame, options.half, options.half, options.right_label);
    render::draw_mark(frame);
    writer.write(frame.rgba);
  });
  writer.finish();
}

}  // namespace vkg::pipeline
