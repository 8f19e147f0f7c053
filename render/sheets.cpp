#include "render/sheets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "body/joint_map.h"
#include "render/skinning.h"

namespace vkg::render {
namespace {

// The motion restricted to `frames`, in that order.
body::Motion select_frames(const body::Motion& motion, const std::vector<int>& frames) {
  body::Motion out;
  out.frames = int(frames.size());
  out.frame_rate = motion.frame_rate;
  out.betas = motion.betas;
  int e = motion.expression_count();
  for (int t : frames) {
    out.poses.insert(out.poses.end(), motion.poses.begin() + size_t(t) * 165,
                     motion.poses.begin() + size_t(t + 1) * 165);
    out.translation.insert(out.translation.end(), motion.translation.begin() + size_t(t) * 3,
                           motion.translation.begin() + size_t(t + 1) * 3);
    out.expressions.insert(out.expressions.end(), motion.expressions.begin() + size_t(t) * e,
                           motion.expressions.begin() + size_t(t + 1) * e);
  }
  return out;
}

// Renders the listed frames of `motion` with one camera; calls place(k, pixels) for each.
void render_frames(Device& device, const body::Model& model, const body::Motion& motion,
                   const std::vector<int>& frames, const Camera& camera,
                   const std::array<float, 3>& colour,
                   const std::function<void(int64_t, std::span<const std::byte>)>& place) {
  body::Motion picked = select_frames(motion, frames);
  RenderJob job;
  job.raster.width = camera.width;
  job.raster.height = camera.height;
  job.raster.colour = colour;
  job.fps = picked.frame_rate;  // one picked frame per rendered frame
  job.frames = picked.frames;
  job.fixed_camera = camera;
  render_motion(device, model, picked, job, place);
}

cv::Mat wrap_sheet_text(Picture& p) {
  return cv::Mat(int(p.height), int(p.width), CV_8UC4, p.rgba.data());
}

}  // namespace

std::vector<int> sheet_frames(int motion_frames, uint32_t count) {
  if (motion_frames <= 0 || count == 0) throw std::invalid_argument("sheet: nothing to show");
  int n = int(std::min<uint32_t>(count, uint32_t(motion_frames)));
  std::vector<int> out;
  for (int k = 0; k < n; ++k)
    out.push_back(n == 1 ? 0 : int(std::lround(double(k) * (motion_frames - 1) / (n - 1))));
  return out;
}

Picture contact_sheet(Device& device, const body::Model& model, const body::Motion& motion,
                      const SheetOptions& o) {
  if (o.cell < 16 || o.columns == 0) throw std::invalid_argument("contact sheet: cell or columns");
  std::vector<int> frames = sheet_frames(motion.frames, o.count);
  uint32_t columns = std::min<uint32_t>(o.columns, uint32_t(frames.size()));
  uint32_t rows = (uint32_t(frames.size()) + columns - 1) / columns;
  // The mark gets a band of its own under the grid, so that it hides no frame.
  uint32_t grid = rows * o.cell, height = grid + mark_height(grid);
  Picture sheet{columns * o.cell, height,
                std::vector<std::byte>(size_t(columns) * o.cell * height * 4, std::byte{255})};
  MeasuredMotion measured = measure_motion(device, model, motion);
  Camera camera =
      camera_for_frame(camera_for_motion(o.camera, motion), measured, o.cell, o.cell, 0, 1);
  cv::Mat image = wrap_sheet_text(sheet);
  double scale = std::max(0.3, o.cell / 600.0);
  render_frames(
      device, model, motion, frames, camera, o.colour,
      [&](int64_t k, std::span<const std::byte> px) {
        int x = int(k % columns) * int(o.cell), y = int(k / columns) * int(o.cell);
        cv::Mat cell(int(o.cell), int(o.cell), CV_8UC4, const_cast<std::byte*>(px.data()));
        cell.copyTo(image(cv::Rect(x, y, int(o.cell), int(o.cell))));
        char stamp[32];
        std::snprintf(stamp, sizeof(stamp), "%.2f s", frames[size_t(k)] / motion.frame_rate);
        cv::putText(image, stamp, cv::Point(x + 4, y + int(24 * scale) + 4),
                    cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(30, 30, 30, 255),
                    std::max(1, int(scale * 2)), cv::LINE_AA);
      });
  for (uint32_t c = 1; c < columns; ++c)
    cv::line(image, cv::Point(int(c * o.cell), 0), cv::Point(int(c * o.cell), int(grid)),
             cv::Scalar(200, 200, 200, 255));
  for (uint32_t r = 1; r <= rows; ++r)
    cv::line(image, cv::Point(0, int(r * o.cell)), cv::Point(int(sheet.width), int(r * o.cell)),
             cv::Scalar(200, 200, 200, 255));
  draw_mark(sheet, grid);
  return sheet;
}

Camera trace_camera(Device& device, const body::Model& model, const body::Motion& motion,
                    const TraceOptions& o) {
  MeasuredMotion measured = measure_motion(device, model, motion);
  return camera_for_frame(camera_for_motion(o.camera, motion), measured, o.size, o.size, 0, 1);
}

Picture trace_map(Device& device, const body::Model& model, const body::Motion& motion,
                  const TraceOptions& o) {
  if (motion.frames <= 0) throw std::invalid_argument("trace: an empty motion");
  int key = o.keyframe < 0 ? motion.frames / 2 : o.keyframe;
  if (key >= motion.frames)
    throw std::invalid_argument("trace: keyframe " + std::to_string(key) + " past the motion's " +
                                std::to_string(motion.frames) + " frames");
  Camera camera = trace_camera(device, model, motion, o);
  Picture picture{o.size, o.size, std::vector<std::byte>(size_t(o.size) * o.size * 4)};
  render_frames(device, model, motion, {key}, camera, o.colour,
                [&](int64_t, std::span<const std::byte> px) {
                  std::memcpy(picture.rgba.data(), px.data(), picture.rgba.size());
                });

  // The joints of every frame, skinned in batches, projected with the same camera.
  uint32_t batch = uint32_t(std::min(motion.frames, 64));
  GpuSkinning skinning(device, model, batch);
  std::vector<std::vector<cv::Point2f>> paths(kTracedJoints.size());
  std::vector<body::FrameParams<double>> frames;
  for (int first = 0; first < motion.frames; first += int(batch)) {
    int count = std::min(int(batch), motion.frames - first);
    frames.clear();
    for (int t = first; t < first + count; ++t) frames.push_back(motion.frame(model, t));
    skinning.skin(frames);
    std::vector<float> joints = skinning.download_joints(uint32_t(count));
    for (int f = 0; f < count; ++f)
      for (size_t k = 0; k < kTracedJoints.size(); ++k) {
        const float* p =
            &joints[(size_t(f) * body::kAllJoints + size_t(kTracedJoints[k].joint)) * 3];
        auto uv = camera.project({p[0], p[1], p[2]});
        paths[k].emplace_back(float(uv[0]), float(uv[1]));
      }
  }
  cv::Mat image = wrap_sheet_text(picture);
  int thickness = std::max(1, int(o.size / 360));
  for (size_t k = 0; k < kTracedJoints.size(); ++k) {
    const auto& rgb = kTracedJoints[k].rgb;
    cv::Scalar colour(rgb[0], rgb[1], rgb[2], 255);
    std::vector<cv::Point> points;
    for (const cv::Point2f& p : paths[k])
      points.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
    cv::polylines(image, points, false, colour, thickness, cv::LINE_AA);
    cv::circle(image, points[size_t(key)], 3 * thickness, colour, cv::FILLED, cv::LINE_AA);
  }
  // Legend, top left.
  double scale = std::max(0.3, o.size / 1800.0);
  for (size_t k = 0; k < kTracedJoints.size(); ++k) {
    const auto& rgb = kTracedJoints[k].rgb;
    cv::Point at(8, int((k + 1) * 28 * scale * 1.4));
    cv::putText(image, kTracedJoints[k].name, at, cv::FONT_HERSHEY_SIMPLEX, scale,
                cv::Scalar(rgb[0], rgb[1], rgb[2], 255), std::max(1, int(scale * 2)), cv::LINE_AA);
  }
  draw_mark(picture);
  return picture;
}

}  // namespace vkg::render
