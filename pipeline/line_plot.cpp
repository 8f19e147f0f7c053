#include "pipeline/line_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace vkg::pipeline {

render::Picture line_plot(const std::vector<Series>& series, const std::string& title,
                          const std::string& x_label, uint32_t width, uint32_t height) {
  render::Picture picture{width, height, std::vector<std::byte>(size_t(width) * height * 4)};
  cv::Mat image(int(height), int(width), CV_8UC4, picture.rgba.data());
  image.setTo(cv::Scalar(255, 255, 255, 255));
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (!(x1 >= x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // nothing to draw: empty axes
  if (x1 == x0) x1 = x0 + 1;
  y0 = std::min(y0, 0.0);
  if (y1 <= y0) y1 = y0 + 1;
  y1 += 0.05 * (y1 - y0);
  const int left = 70, right = int(width) - 20, top = 40, bottom = int(height) - 50;
  auto px = [&](double x, double y) {
    return cv::Point(int(left + (x - x0) / (x1 - x0) * (right - left)),
                     int(bottom - (y - y0) / (y1 - y0) * (bottom - top)));
  };
  const cv::Scalar ink(60, 60, 60, 255), grid(225, 225, 225, 255);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  char text[64];
  for (int k = 0; k <= 4; ++k) {
    const double y = y0 + (y1 - y0) * k / 4, x = x0 + (x1 - x0) * k / 4;
    cv::line(image, px(x0, y), px(x1, y), grid, 1);
    std::snprintf(text, sizeof text, "%.3g", y);
    cv::putText(image, text, {4, px(x0, y).y + 5}, font, 0.45, ink, 1, cv::LINE_AA);
    std::snprintf(text, sizeof text, "%.0f", x);
    cv::putText(image, text, {px(x, y0).x - 12, bottom + 20}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(image, {left, top}, {right, bottom}, ink, 1);
  cv::putText(image, title, {left, 26}, font, 0.6, ink, 1, cv::LINE_AA);
  cv::putText(image, x_label, {(left + right) / 2 - 20, int(height) - 10}, font, 0.5, ink, 1,
              cv::LINE_AA);
  int legend_y = top + 20;
  for (const Series& s : series) {
    // Pictures are RGBA in memory: OpenCV's channel order here is the picture's.
    const cv::Scalar colour(s.rgb[0], s.rgb[1], s.rgb[2], 255);
    std::vector<cv::Point> points;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) points.push_back(px(s.x[i], s.y[i]));
    if (s.dashed) {
      for (size_t i = 0; i + 1 < points.size(); ++i)
        for (int a = points[i].x; a < points[i + 1].x; a += 12)
          cv::line(image, {a, points[i].y}, {std::min(a + 6, points[i + 1].x), points[i].y}, colour,
                   2, cv::LINE_AA);
    } else if (points.size() == 1) {
      cv::circle(image, points[0], 3, colour, cv::FILLED, cv::LINE_AA);
    } else if (!points.empty()) {
      cv::polylines(image, points, false, colour, 2, cv::LINE_AA);
    }
    cv::line(image, {right - 230, legend_y - 4}, {right - 200, legend_y - 4}, colour, 2);
    cv::putText(image, s.label, {right - 192, legend_y}, font, 0.45, ink, 1, cv::LINE_AA);
    legend_y += 20;
  }
  return picture;
}

}  // namespace vkg::pipeline
