#include "body/motion.h"

#include <stdexcept>

#include "io/npz.h"

namespace vkg::body {
namespace {

std::vector<double> read_checked(const io::NpzReader& npz, const std::string& key,
                                 const std::vector<size_t>& shape, io::Array* array_out) {
  io::Array array = npz.read(key);
  io::require_shape(array, shape, npz.where(key));
  std::vector<double> values = io::to_double(array, npz.where(key));
  io::require_finite(values, npz.where(key));
  *array_out = std::move(array);
  return values;
}

}  // namespace

FrameParams<double> Motion::frame(const Model& model, int t) const {
  if (t < 0 || t >= frames)
    throw std::out_of_range("motion frame " + std::to_string(t) + " of " + std::to_string(frames));
  FrameParams<double> p = FrameParams<double>::zero(model);
  set_full_pose(std::span<const double>(poses.data() + size_t(t) * kFullPose, kFullPose), p);
  for (int c = 0; c < 3; ++c) p.translation[c] = translation[3 * size_t(t) + c];
  for (int l = 0; l < model.num_betas && l < int(betas.size()); ++l) p.betas[l] = betas[l];
  const int E = expression_count();
  for (int l = 0; l < model.num_expression && l < E; ++l)
    p.expression[l] = expressions[size_t(t) * E + l];
  return p;
}

Motion read_motion(const std::filesystem::path& path, int min_betas, int min_expression) {
  io::NpzReader npz(path);
  Motion m;
  io::Array array;
  m.poses = read_checked(npz, "poses", {io::kAny, size_t(kFullPose)}, &array);
  m.frames = static_cast<int>(array.shape[0]);
  if (m.frames == 0) throw std::runtime_error(npz.where("poses") + ": has no frames");
  const size_t T = size_t(m.frames);
  m.translation = read_checked(npz, "trans", {T, 3}, &array);
  m.betas = read_checked(npz, "betas", {io::kAny}, &array);
  if (m.betas.size() < size_t(min_betas))
    throw std::runtime_error(npz.where("betas") + ": expected at least " +
                             std::to_string(min_betas) + " values, got " +
                             std::to_string(m.betas.size()));
  m.expressions = read_checked(npz, "expressions", {T, io::kAny}, &array);
  if (array.shape[1] < size_t(min_expression))
    throw std::runtime_error(npz.where("expressions") + ": expected at least " +
                             std::to_string(min_expression) + " coefficients per frame, got " +
                             std::to_string(array.shape[1]));
  if (npz.contains("mocap_frame_rate")) {
    std::vector<double> rate = read_checked(npz, "mocap_frame_rate", {}, &array);
    if (rate[0] <= 0)
      throw std::runtime_error(npz.where("mocap_frame_rate") + ": must be positive");
    m.frame_rate = rate[0];
  }
  return m;
}

void write_motion(const std::filesystem::path& path, const Motion& m) {
  const size_t T = size_t(m.frames);
  auto f32 = [](const std::vector<double>& v, std::vector<size_t> shape) {
    std::vector<float> f(v.begin(), v.end());
    return io::make_array(std::span<const float>(f), std::move(shape));
  };
  std::vector<double> rate = {m.frame_rate};
  io::write_npz(path, {{"poses", f32(m.poses, {T, size_t(kFullPose)})},
                       {"trans", f32(m.translation, {T, 3})},
                       {"betas", f32(m.betas, {m.betas.size()})},
                       {"expressions", f32(m.expressions, {T, size_t(m.expression_count())})},
                       {"mocap_frame_rate", io::make_array(std::span<const double>(rate), {})}});
}

}  // namespace vkg::body
