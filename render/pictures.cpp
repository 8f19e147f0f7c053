#include "render/pictures.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "io/atomic_file.h"
#include "io/error.h"

namespace vkg::render {
namespace {

void write_encoded(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes))
    throw std::runtime_error("cannot encode a PNG for " + path.string());
  io::write_file_atomic(path, std::as_bytes(std::span(bytes)));
}

cv::Mat wrap(Picture& p) {
  return cv::Mat(int(p.height), int(p.width), CV_8UC4, p.rgba.data());
}

}  // namespace

void write_png(const std::filesystem::path& path, const Picture& picture) {
  cv::Mat rgba(int(picture.height), int(picture.width), CV_8UC4,
               const_cast<std::byte*>(picture.rgba.data()));
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  write_encoded(path, bgr);
}

void write_png16(const std::filesystem::path& path, uint32_t width, uint32_t height,
                 std::span<const uint16_t> values) {
  cv::Mat grey(int(height), int(width), CV_16UC1, const_cast<uint16_t*>(values.data()));
  write_encoded(path, grey);
}

Picture read_picture(const std::filesystem::path& path, uint32_t width, uint32_t height) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path.string() + ": no such image file");
  // OpenCV would also print its own warning for an unreadable file; the error below says it.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (bgr.empty())
    throw InputError(path.string() + ": not an image OpenCV can read (PNG, JPEG, ...)");
  cv::Mat sized, rgba;
  cv::resize(bgr, sized, cv::Size(int(width), int(height)), 0, 0, cv::INTER_AREA);
  cv::cvtColor(sized, rgba, cv::COLOR_BGR2RGBA);
  Picture p{width, height, std::vector<std::byte>(size_t(width) * height * 4)};
  std::memcpy(p.rgba.data(), rgba.data, p.rgba.size());
  return p;
}

namespace {

// The mark's text and where it sits in a frame of width x height, sized for `sized_for`.
struct MarkLayout {
  const std::string text = "generated";
  double scale;
  int thickness, pad, baseline = 0;
  cv::Size size;
  explicit MarkLayout(uint32_t sized_for)
      : scale(std::max(0.35, sized_for / 1080.0 * 1.1)),
        thickness(std::max(1, int(std::lround(scale * 2)))) {
    size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
    pad = std::max(3, int(size.height / 2));
  }
  cv::Point origin(uint32_t width, uint32_t height) const {
    return {int(width) - size.width - 2 * pad, int(height) - baseline - 2 * pad};
  }
  // The box, from its top left corner down to `pad` above the frame's bottom.
  cv::Rect box(uint32_t width, uint32_t height) const {
    cv::Point o = origin(width, height);
    return {o.x - pad, o.y - size.height - pad, size.width + 2 * pad,
            size.height + baseline + 2 * pad};
  }
};

}  // namespace

PixelRect mark_box(uint32_t width, uint32_t height, uint32_t sized_for) {
  cv::Rect box = MarkLayout(sized_for ? sized_for : height).box(width, height) &
                 cv::Rect(0, 0, int(width), int(height));
  if (box.empty()) return {};
  return {uint32_t(box.x), uint32_t(box.y), uint32_t(box.width), uint32_t(box.height)};
}

uint32_t mark_height(uint32_t sized_for) {
  MarkLayout m(sized_for);
  return uint32_t(m.size.height + m.baseline + 3 * m.pad);  // the box and the gap below it
}

void draw_mark(Picture& frame, uint32_t sized_for) {
  cv::Mat image = wrap(frame);
  MarkLayout m(sized_for ? sized_for : frame.height);
  const std::string& text = m.text;
  double scale = m.scale;
  int thickness = m.thickness;
  cv::Point origin = m.origin(frame.width, frame.height);
  cv::Rect box = m.box(frame.width, frame.height);
  box &= cv::Rect(0, 0, int(frame.width), int(frame.height));
  cv::Mat region = image(box);
  region = region * 0.35 + cv::Scalar(0, 0, 0, 255 * 0.65);  // darkened box, opaque
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255, 255),
              thickness, cv::LINE_AA);
}

void composite_over(Picture& frame, const std::array<float, 3>& clear, const Picture& background) {
  if (background.width != frame.width || background.height != frame.height)
    throw std::invalid_argument("composite_over: background size differs from the frame's");
  uint8_t* f = reinterpret_cast<uint8_t*>(frame.rgba.data());
  const uint8_t* b = reinterpret_cast<const uint8_t*>(background.rgba.data());
  float c[3] = {clear[0] * 255, clear[1] * 255, clear[2] * 255};
  for (size_t i = 0; i < frame.rgba.size(); i += 4) {
    float keep = 1.0f - f[i + 3] / 255.0f;  // the clear colour's share of the pixel
    if (keep <= 0) continue;
    for (int k = 0; k < 3; ++k) {
      float v = f[i + k] - keep * c[k] + keep * b[i + k];
      f[i + k] = uint8_t(std::clamp(std::lround(v), 0L, 255L));
    }
    f[i + 3] = 255;
  }
}

}  // namespace vkg::render
