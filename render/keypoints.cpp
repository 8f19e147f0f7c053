#include "render/keypoints.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <span>

namespace vkg::render {
namespace {

constexpr double kMinConfidence = 0.1;

// BODY_25 limbs (OpenPose's pose pairs).
constexpr int kBodyPairs[][2] = {{1, 8},   {1, 2},   {1, 5},   {2, 3},   {3, 4},   {5, 6},
                                 {6, 7},   {8, 9},   {9, 10},  {10, 11}, {8, 12},  {12, 13},
                                 {13, 14}, {1, 0},   {0, 15},  {15, 17}, {0, 16},  {16, 18},
                                 {14, 19}, {19, 20}, {14, 21}, {11, 22}, {22, 23}, {11, 24}};

void draw_points(cv::Mat& image, std::span<const double> p, const cv::Scalar& colour, int radius) {
  for (size_t i = 0; i + 2 < p.size(); i += 3)
    if (p[i + 2] > kMinConfidence)
      cv::circle(image, cv::Point2d(p[i], p[i + 1]), radius, colour, cv::FILLED, cv::LINE_AA);
}

}  // namespace

void draw_keypoints(Picture& frame, const fitting::PersonKeypoints& person) {
  cv::Mat image(int(frame.height), int(frame.width), CV_8UC4, frame.rgba.data());
  int thickness = std::max(1, int(frame.height / 360));
  const auto& b = person.body;
  for (const auto& pair : kBodyPairs) {
    const double* p = &b[size_t(3 * pair[0])];
    const double* q = &b[size_t(3 * pair[1])];
    if (p[2] > kMinConfidence && q[2] > kMinConfidence)
      cv::line(image, cv::Point2d(p[0], p[1]), cv::Point2d(q[0], q[1]),
               cv::Scalar(255, 60, 40, 255), thickness, cv::LINE_AA);
  }
  draw_points(image, person.body, cv::Scalar(255, 220, 0, 255), 2 * thickness);
  draw_points(image, person.left_hand, cv::Scalar(40, 200, 255, 255), thickness);
  draw_points(image, person.right_hand, cv::Scalar(40, 255, 120, 255), thickness);
  draw_points(image, person.face, cv::Scalar(255, 255, 255, 255), thickness);
}

}  // namespace vkg::render
