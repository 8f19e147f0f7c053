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
  // Ticks at whole multiples of the step, counted rather than summed (no drift).
  for (auto k = std::llround(std::ceil(yr.lo / ys)); double(k) * ys <= yr.hi; ++k) {
    const double y = double(k) * ys;
    const int v = int(std::lround(py(y)));
    cv::line(image, {left, v}, {W - right, v}, grid, 1);
    cv::putText(image, tick_label(y, ys), {8, v + 5}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  for (auto k = std::llround(std::ceil(xr.lo / xs)); double(k) * xs <= xr.hi; ++k) {
    const double x = double(k) * xs;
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
  std::vector<std::vector<cv::Point>> curves;
  for (const ChartSeries& s : chart.series) {
    std::vector<cv::Point> points;
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        points.emplace_back(int(std::lround(px(s.x[i]))), int(std::lround(py(s.y[i]))));
    cv::polylines(image, points, false, bgr(s.rgb), s.thickness, cv::LINE_AA);
    if (s.markers)
      for (const cv::Point& p : points)
        cv::circle(image, p, 4, bgr(s.rgb), cv::FILLED, cv::LINE_AA);
    curves.push_back(std::move(points));
  }

  // Legend: series first, then the reference lines (dashed), in the plot's corner that hides
  // the least of the curves (their points inside it and their segments crossing it); bottom
  // right on a tie, where falling loss curves leave room.
  const auto hidden_by = [&](const cv::Rect& box) {
    size_t hidden = 0;
    for (const std::vector<cv::Point>& curve : curves)
      for (size_t i = 0; i < curve.size(); ++i) {
        hidden += box.contains(curve[i]);
        if (i + 1 == curve.size()) continue;
        cv::Point from = curve[i], to = curve[i + 1];  // clipLine clips them in place
        hidden += cv::clipLine(box, from, to);
      }
    return hidden;
  };
  const int entries = int(chart.series.size() + chart.lines.size());
  const cv::Size box_size(254, 6 + 18 * entries);
  const std::array<cv::Point, 4> corners = {{
      {W - right - 4 - box_size.width, H - bottom - 4 - box_size.height},
      {W - right - 4 - box_size.width, top + 4},
      {left + 4, top + 4},
      {left + 4, H - bottom - 4 - box_size.height},
  }};
  cv::Rect box(corners[0], box_size);
  size_t least = hidden_by(box);
  for (size_t c = 1; c < corners.size(); ++c) {
    const cv::Rect candidate(corners[c], box_size);
    if (const size_t n = hidden_by(candidate); n < least) box = candidate, least = n;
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
