#include "runtime/fill.h"

#include <algorithm>
#include <stdexcept>

#include "runtime/device.h"

namespace vkg {

void record_fill(Recording& rec, const Buffer& buffer, float value, uint32_t offset,
                 uint32_t count) {
  if ((uint64_t(offset) + count) * 4 > buffer.size())
    throw std::invalid_argument("fill: " + std::to_string(count) + " floats at " +
                                std::to_string(offset) + " overrun a buffer of " +
                                std::to_string(buffer.size() / 4));
  if (count == 0) return;
  struct {
    uint32_t offset, count;
    float value;
  } push{offset, count, value};
  const Pipeline& pipeline =
      rec.device().pipelines().get({"fill.comp", {Binding::Write}, {}, sizeof(push)});
  uint32_t groups = std::min<uint32_t>((count + 255) / 256, 1024);
  rec.dispatch(pipeline, {buffer}, {groups}, push, "fill");
}

}  // namespace vkg
