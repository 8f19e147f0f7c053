#include "render/render_motion.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "body/joint_map.h"
#include "render/skinning.h"

namespace vkg::render {

CameraKind parse_camera(const std::string& name) {
  if (name == "fit") return CameraKind::Fit;
  if (name == "framing") return CameraKind::Framing;
  if (name == "orbit") return CameraKind::Orbit;
  throw std::invalid_argument("unknown camera '" + name + "' (fit, framing or orbit)");
}

int64_t frame_count(const body::Motion& motion, const RenderJob& job) {
  if (job.frames >= 0) return job.frames;
  return std::max<int64_t>(1, std::llround(motion.frames * job.fps / motion.frame_rate));
}

int motion_frame_at(const body::Motion& motion, double fps, int64_t t) {
  double at = std::round(double(t) * motion.frame_rate / fps);
  return int(std::clamp(at, 0.0, double(motion.frames - 1)));
}

MeasuredMotion measure_motion(Device& device, const body::Model& model,
                              const body::Motion& motion) {
  if (motion.frames <= 0) throw std::invalid_argument("measure_motion: an empty motion");
  // At most 64 evenly spread frames, every 4th vertex: enough for the extent of the motion.
  int samples = std::min(motion.frames, 64);
  std::vector<body::FrameParams<double>> frames;
  for (int i = 0; i < samples; ++i)
    frames.push_back(
        motion.frame(model, int(int64_t(i) * (motion.frames - 1) / std::max(1, samples - 1))));
  GpuSkinning skinning(device, model, uint32_t(samples));
  skinning.skin(frames);
  std::vector<float> positions = skinning.download_positions(uint32_t(samples));
  std::vector<float> joints = skinning.download_joints(uint32_t(samples));
  MeasuredMotion m;
  for (size_t v = 0; v < positions.size() / 3; v += 4)
    m.points.insert(m.points.end(), positions.begin() + 3 * v, positions.begin() + 3 * v + 3);
  Vec3 up{}, side{};
  for (int f = 0; f < samples; ++f) {
    const float* j = &joints[size_t(f) * body::kAllJoints * 3];
    for (int k = 0; k < 3; ++k) {
      up[k] += j[3 * 12 + k] - j[3 * 0 + k];   // pelvis -> neck
      side[k] += j[3 * 1 + k] - j[3 * 2 + k];  // right hip -> left hip
    }
  }
  m.up = up;
  // The body's front: left x up (SMPL-X: +x left, +y up, +z front).
  m.forward = {side[1] * up[2] - side[2] * up[1], side[2] * up[0] - side[0] * up[2],
               side[0] * up[1] - side[1] * up[0]};
  return m;
}

Camera camera_for_frame(CameraKind kind, const MeasuredMotion& measured, uint32_t width,
                        uint32_t height, int64_t t, int64_t frames) {
  if (kind == CameraKind::Fit) {
    Camera c = fitting_camera(width, height);
    fit_depth_range(c, measured.points);
    return c;
  }
  MotionExtent extent{measured.points, measured.up, measured.forward};
  double azimuth = kind == CameraKind::Orbit
                       ? 2 * std::numbers::pi * double(t) / double(std::max<int64_t>(frames, 1))
                       : 0;
  return framing_camera(extent, width, height, azimuth);
}

void render_motion(Device& device, const body::Model& model, const body::Motion& motion,
                   const RenderJob& job,
                   const std::function<void(int64_t, std::span<const std::byte>)>& consume) {
  if (motion.frames <= 0) throw std::invalid_argument("render: the motion has no frames");
  int64_t total = frame_count(motion, job);
  MeasuredMotion measured = measure_motion(device, model, motion);
  // The orbit turns; fit and framing cameras are the same for every frame.
  bool turning = job.camera == CameraKind::Orbit && !job.fixed_camera;
  Camera fixed = job.fixed_camera ? *job.fixed_camera
                                  : camera_for_frame(job.camera, measured, job.raster.width,
                                                     job.raster.height, 0, total);
  uint32_t batch = uint32_t(std::clamp<int64_t>(job.batch, 1, std::max<int64_t>(total, 1)));
  GpuSkinning skinning(device, model, batch);
  Rasterizer raster(device, model, skinning.vertices(), job.raster);
  uint32_t ring = raster.ring_size();

  // Slots handed to the worker in order; a slot is free again once consumed.
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::pair<int64_t, uint32_t>> ready;
  std::vector<bool> busy(ring, false);
  bool done = false;
  std::exception_ptr failure;
  std::thread worker([&] {
    for (;;) {
      std::pair<int64_t, uint32_t> item;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return !ready.empty() || done || failure; });
        if (ready.empty() || failure) return;
        item = ready.front();
        ready.pop_front();
      }
      try {
        consume(item.first, raster.pixels(item.second));
      } catch (...) {
        std::lock_guard lock(mutex);
        failure = std::current_exception();
      }
      {
        std::lock_guard lock(mutex);
        busy[item.second] = false;
      }
      changed.notify_all();
    }
  });

  auto failed = [&] {
    std::lock_guard lock(mutex);
    return bool(failure);
  };
  auto finish = [&] {
    {
      std::lock_guard lock(mutex);
      done = true;
    }
    changed.notify_all();
    worker.join();
  };
  try {
    std::vector<body::FrameParams<double>> frames;
    for (int64_t first = 0; first < total && !failed(); first += batch) {
      uint32_t count = uint32_t(std::min<int64_t>(batch, total - first));
      frames.clear();
      for (uint32_t i = 0; i < count; ++i)
        frames.push_back(motion.frame(model, motion_frame_at(motion, job.fps, first + i)));
      // Skinning overwrites the vertices: every slot's rendering is done (render() waits),
      // and the worker only reads readback buffers.
      skinning.skin(frames);
      for (uint32_t i = 0; i < count; ++i) {
        int64_t t = first + i;
        uint32_t slot = uint32_t(t % ring);
        {
          std::unique_lock lock(mutex);
          changed.wait(lock, [&] { return !busy[slot] || failure; });
          if (failure) break;
          busy[slot] = true;
        }
        Camera camera = turning ? camera_for_frame(job.camera, measured, job.raster.width,
                                                   job.raster.height, t, total)
                                : fixed;
        raster.render(slot, i, camera);
        {
          std::lock_guard lock(mutex);
          ready.emplace_back(t, slot);
        }
        changed.notify_all();
      }
    }
  } catch (...) {
    {
      std::lock_guard lock(mutex);
      if (!failure) failure = std::current_exception();
    }
    finish();
    std::rethrow_exception(failure);
  }
  finish();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace vkg::render
