// The chart's legend stays off the data: it goes to the plot corner that hides the fewest
// points, bottom right when that corner is empty.
#include "render/chart.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

namespace vkg::render {
namespace {

// write_chart's layout: margins of 80 (left), 24 (right), 44 (top) and 56 (bottom) pixels;
// y from 0 to 5 % above the highest point.
cv::Point pixel_of(const Chart& chart, double x, double y, double x_hi, double y_hi) {
  const int W = int(chart.width), H = int(chart.height);
  const double u = 80 + x / x_hi * (W - 80 - 24), v = H - 56 - y / (1.05 * y_hi) * (H - 44 - 56);
  return {int(std::lround(u)), int(std::lround(v))};
}

// Points on a line from (x0, y0) to (x1, y1), 11 of them, with markers; (0, 1) fixes the
// ranges at [0, 1] and [0, 1.05].
Chart points(double x0, double y0, double x1, double y1) {
  ChartSeries s{.label = "points", .rgb = {0, 0, 255}, .x = {0}, .y = {1}, .markers = true};
  for (int i = 0; i <= 10; ++i) {
    s.x.push_back(x0 + (x1 - x0) * i / 10.0);
    s.y.push_back(y0 + (y1 - y0) * i / 10.0);
  }
  Chart chart;
  chart.series.push_back(s);
  return chart;
}

// How many of the series' points show its blue at their centre.
int visible_points(const Chart& chart, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("vkg_chart_test_" + std::to_string(::getpid()) + "_" + name + ".png");
  write_chart(path, chart);
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  std::filesystem::remove(path);
  EXPECT_FALSE(image.empty());
  int visible = 0;
  const ChartSeries& s = chart.series.front();
  for (size_t i = 0; i < s.x.size(); ++i) {
    const cv::Vec3b& bgr = image.at<cv::Vec3b>(pixel_of(chart, s.x[i], s.y[i], 1, 1));
    visible += bgr[0] > 200 && bgr[1] < 60 && bgr[2] < 60;
  }
  return visible;
}

TEST(Chart, TheLegendLeavesEveryPointInView) {
  // Along the bottom, right of the middle: under the legend's usual place.
  EXPECT_EQ(visible_points(points(0.6, 0.01, 1.0, 0.03), "bottom"), 12);
  // Along the top as well: one corner is still free.
  Chart both = points(0.6, 0.01, 1.0, 0.03);
  for (int i = 0; i <= 10; ++i) {
    both.series[0].x.push_back(0.6 + 0.04 * i);
    both.series[0].y.push_back(0.99);
  }
  EXPECT_EQ(visible_points(both, "both"), 23);
}

}  // namespace
}  // namespace vkg::render
