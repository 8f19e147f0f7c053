#pragma once
// Reproducible random frames for tests, conformance cases and benchmarks. Every value is
// representable in float32, so a float GPU path and the double reference see the same input.
#include <cstdint>
#include <vector>

#include "body/model.h"
#include "body/params.h"

namespace vkg::body {

struct RandomPoseRange {
  double angle = 0.6;        // each axis-angle component uniform in [-angle, angle]
  double translation = 1.0;  // each component uniform in [-translation, translation]
  double coefficient = 2.0;  // betas and expression uniform in [-coefficient, coefficient]
};

std::vector<FrameParams<double>> random_frames(const Model& model, int count, uint32_t seed,
                                               const RandomPoseRange& range = {});

}  // namespace vkg::body
