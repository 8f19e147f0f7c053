#include "nn/ops/eltwise.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "runtime/device.h"

namespace vkg::nn {
namespace {

struct Push {
  uint32_t count;
  float slope;
};

void check(const char* op, const BufferRange& r, uint32_t count, const char* name) {
  if (uint64_t(count) * 4 > r.size)
    throw std::invalid_argument(std::string(op) + ": " + name + " holds " +
                                std::to_string(r.size / 4) + " floats, needs " +
                                std::to_string(count));
}

Groups groups_for(uint32_t count) {
  return {std::clamp<uint32_t>((count + 255) / 256, 1, 1024)};
}

}  // namespace

void record_leaky_relu(Recording& rec, BufferRange x, BufferRange y, uint32_t count, float slope) {
  check("leaky_relu", x, count, "x");
  check("leaky_relu", y, count, "y");
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"eltwise.comp", {Binding::Read, Binding::Write}, {}, sizeof(Push)});
  rec.dispatch(pipeline, {x, y}, groups_for(count), Push{count, slope}, "leaky_relu");
}

void record_leaky_relu_backward(Recording& rec, BufferRange x, BufferRange dy, BufferRange dx,
                                uint32_t count, float slope, bool accumulate) {
  check("leaky_relu_backward", x, count, "x");
  check("leaky_relu_backward", dy, count, "dy");
  check("leaky_relu_backward", dx, count, "dx");
  const Pipeline& pipeline =
      rec.device().pipelines().get({"eltwise_backward.comp",
                                    {Binding::Read, Binding::Read, Binding::ReadWrite},
                                    {accumulate},
                                    sizeof(Push)});
  rec.dispatch(pipeline, {x, dy, dx}, groups_for(count), Push{count, slope}, "leaky_relu_backward");
}

}  // namespace vkg::nn
