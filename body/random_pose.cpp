#include "body/random_pose.h"

#include <random>

namespace vkg::body {

std::vector<FrameParams<double>> random_frames(const Model& model, int count, uint32_t seed,
                                               const RandomPoseRange& range) {
  std::mt19937 engine(seed);
  // Uniform in [-limit, limit] from the raw engine (std distributions differ by library).
  auto uniform = [&engine](double limit) {
    double u = (double(engine()) + 0.5) / 4294967296.0;
    return double(float(limit * (2 * u - 1)));
  };
  std::vector<FrameParams<double>> frames;
  for (int t = 0; t < count; ++t) {
    FrameParams<double> p = FrameParams<double>::zero(model);
    for (double& b : p.betas) b = uniform(range.coefficient);
    for (double& e : p.expression) e = uniform(range.coefficient);
    std::array<double, kFullPose> pose;
    for (double& r : pose) r = uniform(range.angle);
    set_full_pose<double>(pose, p);
    for (double& x : p.translation) x = uniform(range.translation);
    frames.push_back(std::move(p));
  }
  return frames;
}

}  // namespace vkg::body
