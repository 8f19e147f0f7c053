#include "render/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/atomic_file.h"

namespace vkg::render {
namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

// A step of 1, 2 or 5 times a power of ten giving about `count` ticks over the range.
double tick_step(double span, int count) {
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

std::string tick_label(double v, double step) {
  char text[32];
  const int decimals = std::max(0, int(-std::floor(std::log10(step))));
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

cv::Scalar bgr(const std::array<uint8_t, 3>& rgb) {
  return cv::Scalar(rgb[2], rgb[1], rgb[0]);
}

}  // namespace

void write_chart(const std::filesystem::path& path, const Chart& chart) {
  Range xr, yr;
  for (const ChartSeries& s : chart.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("chart series '" + s.label + "': x and y differ in length");
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xr.add(s.x[i]);
        yr.add(s.y[i]);
      }
  }
  if (xr.empty()) throw std::invalid_argument("chart '" + chart.title + "': nothing to plot");
  for (const ChartLine& l : chart.lines) yr.add(l.y);
  yr.lo = std::min(yr.lo, 0.0);  // losses and errors read against zero
  if (xr.hi == xr.lo) xr.hi = xr.lo + 1;
  yr.hi += 0.05 * (yr.hi - yr.lo) + (yr.hi == yr.lo ? 1 : 0);

  const int W = int(chart.width), H = int(chart.height);
  const int left = 80, right = 24, top = 44, bottom = 56;
  cv::Mat image(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto px = [&](double x) {
    return left + (x - xr.lo) / (xr.hi - xr.lo) * (W - left - right);
  };
  const auto py = [&](double y) {
    return H - bottom - (y - yr.lo) / (yr.hi - yr.lo) * (H - top - bottom);
  };
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;

  const double ys = tick_step(yr.hi - yr.lo, 6), xs = tick_step(xr.hi - xr.lo, 8);
  for (double y = std::ceil(yr.lo / ys) * ys; y <= yr.hi; y += ys) {
    const int v = int(std::lround(py(y)));
    cv::line(image, {left, v}, {W - right, v}, grid, 1);
    cv::putText(image, tick_label(y, ys), {8, v + 5}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  for (double x = std::ceil(xr.lo / xs) * xs; x <= xr.hi; x += xs) {
    const int u = int(std::lround(px(x)));
    cv::line(image, {u, top}, {u, H - bottom}, grid, 1);
    cv::putText(image, tick_label(x, xs), {u - 14, H - bottom + 20}, font, 0.45, ink, 1,
                cv::LINE_AA);
  }
  cv::rectangle(image, {left, top}, {W - right, H - bottom}, ink, 1);
  cv::putText(image, chart.title, {left, 28}, font, 0.65, ink, 1, cv::LINE_AA);
  cv::putText(image, chart.x_label, {W / 2 - 30, H - 12}, font, 0.5, ink, 1, cv::LINE_AA);
  cv::putText(image, chart.y_label, {8, top - 10}, font, 0.45, ink, 1, cv::LINE_AA);

  for (const ChartLine& l : chart.lines) {
    const int v = int(std::lround(py(l.y)));
    for (int u = left; u < W - right; u += 14)
      cv::line(image, {u, v}, {std::min(u + 7, W - right), v}, bgr(l.rgb), 1, cv::LINE_AA);
  }
  std::vector<cv::Point> drawn;
  for (const ChartSeries& s : chart.series) {
    std::vector<cv::Point> points;
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        points.emplace_back(int(std::lround(px(s.x[i]))), int(std::lround(py(s.y[i]))));
    cv::polylines(image, points, false, bgr(s.rgb), s.thickness, cv::LINE_AA);
    if (s.markers)
      for (const cv::Point& p : points)
        cv::circle(image, p, 4, bgr(s.rgb), cv::FILLED, cv::LINE_AA);
    // The curve as well as its points: every 4 pixels along each segment.
    for (size_t i = 0; i < points.size(); ++i) {
      const cv::Point from = points[i], to = i + 1 < points.size() ? points[i + 1] : from;
      const int steps = std::max(std::abs(to.x - from.x), std::abs(to.y - from.y)) / 4 + 1;
      for (int k = 0; k < steps; ++k)
        drawn.emplace_back(from.x + (to.x - from.x) * k / steps,
                           from.y + (to.y - from.y) * k / steps);
    }
  }

  // Legend: series first, then the reference lines (dashed), in the plot's corner that hides
  // the least of the curves; bottom right on a tie, where falling loss curves leave room.
  const int entries = int(chart.series.size() + chart.lines.size());
  const int box_width = 254, box_height = 6 + 18 * entries;
  const std::array<cv::Point, 4> corners = {{
      {W - right - 4 - box_width, H - bottom - 4 - box_height},
      {W - right - 4 - box_width, top + 4},
      {left + 4, top + 4},
      {left + 4, H - bottom - 4 - box_height},
  }};
  cv::Rect box;
  size_t hidden = std::numeric_limits<size_t>::max();
  for (const cv::Point& corner : corners) {
    const cv::Rect candidate(corner, cv::Size(box_width, box_height));
    const size_t n = size_t(std::count_if(
        drawn.begin(), drawn.end(), [&](const cv::Point& p) { return candidate.contains(p); }));
    if (n < hidden) box = candidate, hidden = n;
  }
  const int key = box.x + 8;
  int row = box.y + 14;
  cv::rectangle(image, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image, box, grid, 1);
  auto legend = [&](const std::string& label, const std::array<uint8_t, 3>& rgb, bool dashed) {
    if (dashed) {
      cv::line(image, {key, row - 4}, {key + 8, row - 4}, bgr(rgb), 1, cv::LINE_AA);
      cv::line(image, {key + 14, row - 4}, {key + 22, row - 4}, bgr(rgb), 1, cv::LINE_AA);
    } else {
      cv::line(image, {key, row - 4}, {key + 22, row - 4}, bgr(rgb), 2, cv::LINE_AA);
    }
    cv::putText(image, label, {key + 30, row}, font, 0.45, ink, 1, cv::LINE_AA);
    row += 18;
  };
  for (const ChartSeries& s : chart.series) legend(s.label, s.rgb, false);
  for (const ChartLine& l : chart.lines) legend(l.label, l.rgb, true);

  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes))
    throw std::runtime_error("cannot encode a PNG for " + path.string());
  io::write_file_atomic(path, std::as_bytes(std::span(bytes)));
}

}  // namespace vkg::render
