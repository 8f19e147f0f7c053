#include "render/keypoints.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "io/atomic_file.h"
#include "io/error.h"

namespace vkg::render {
namespace {

constexpr float kMinConfidence = 0.1f;

// BODY_25 limbs (OpenPose's pose pairs).
constexpr int kBodyPairs[][2] = {{1, 8},   {1, 2},   {1, 5},   {2, 3},   {3, 4},   {5, 6},
                                 {6, 7},   {8, 9},   {9, 10},  {10, 11}, {8, 12},  {12, 13},
                                 {13, 14}, {1, 0},   {0, 15},  {15, 17}, {0, 16},  {16, 18},
                                 {14, 19}, {19, 20}, {14, 21}, {11, 22}, {22, 23}, {11, 24}};

std::vector<float> read_points(const nlohmann::json& person, const char* key, size_t points,
                               const std::filesystem::path& path) {
  std::vector<float> out;
  if (!person.contains(key)) return out;
  const nlohmann::json& a = person[key];
  if (!a.is_array() || (!a.empty() && a.size() != 3 * points))
    throw InputError(path.string() + ": people[0]." + key + " must be an array of " +
                     std::to_string(3 * points) + " numbers (x, y, confidence per point)");
  for (const nlohmann::json& v : a) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw InputError(path.string() + ": people[0]." + key + " holds a non-finite or non-number");
    out.push_back(v.get<float>());
  }
  return out;
}

void draw_points(cv::Mat& image, const std::vector<float>& p, const cv::Scalar& colour,
                 int radius) {
  for (size_t i = 0; i + 2 < p.size(); i += 3)
    if (p[i + 2] > kMinConfidence)
      cv::circle(image, cv::Point2f(p[i], p[i + 1]), radius, colour, cv::FILLED, cv::LINE_AA);
}

}  // namespace

OverlayPoints read_overlay_file(const std::filesystem::path& path) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(io::read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": not valid OpenPose JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || !doc.contains("people") || !doc["people"].is_array())
    throw InputError(path.string() + ": expected an object with a 'people' array");
  OverlayPoints out;
  if (doc["people"].empty()) return out;
  const nlohmann::json& person = doc["people"][0];
  if (!person.is_object()) throw InputError(path.string() + ": people[0] must be an object");
  out.body = read_points(person, "pose_keypoints_2d", 25, path);
  out.left_hand = read_points(person, "hand_left_keypoints_2d", 21, path);
  out.right_hand = read_points(person, "hand_right_keypoints_2d", 21, path);
  out.face = read_points(person, "face_keypoints_2d", 70, path);
  return out;
}

std::vector<OverlayPoints> read_overlay_folder(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder))
    throw InputError(folder.string() + ": not a folder of OpenPose keypoint files");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    std::string name = e.path().filename().string();
    if (name.size() > 15 && name.ends_with("_keypoints.json")) files.push_back(e.path());
  }
  if (files.empty()) throw InputError(folder.string() + ": no *_keypoints.json files");
  std::sort(files.begin(), files.end());
  std::vector<OverlayPoints> out;
  for (const auto& f : files) out.push_back(read_overlay_file(f));
  return out;
}

void draw_keypoints(Picture& frame, const OverlayPoints& points) {
  cv::Mat image(int(frame.height), int(frame.width), CV_8UC4, frame.rgba.data());
  int thickness = std::max(1, int(frame.height / 360));
  const std::vector<float>& b = points.body;
  if (b.size() == 75)
    for (const auto& pair : kBodyPairs) {
      const float* p = &b[3 * pair[0]];
      const float* q = &b[3 * pair[1]];
      if (p[2] > kMinConfidence && q[2] > kMinConfidence)
        cv::line(image, cv::Point2f(p[0], p[1]), cv::Point2f(q[0], q[1]),
                 cv::Scalar(255, 60, 40, 255), thickness, cv::LINE_AA);
    }
  draw_points(image, points.body, cv::Scalar(255, 220, 0, 255), 2 * thickness);
  draw_points(image, points.left_hand, cv::Scalar(40, 200, 255, 255), thickness);
  draw_points(image, points.right_hand, cv::Scalar(40, 255, 120, 255), thickness);
  draw_points(image, points.face, cv::Scalar(255, 255, 255, 255), thickness);
}

}  // namespace vkg::render
