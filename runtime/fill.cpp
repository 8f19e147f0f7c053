#include "runtime/fill.h"

#include <algorithm>
#include <stdexcept>

#include "runtime/device.h"
#include "shaders/common/fill_push.h"

namespace vkg {

void record_fill(Recording& rec, const Buffer& buffer, float value, uint32_t offset,
                 uint32_t count) {
  if ((uint64_t(offset) + count) * 4 > buffer.size())
    throw std::invalid_argument("fill: " + std::to_string(count) + " floats at " +
                                std::to_string(offset) + " overrun a buffer of " +
                                std::to_string(buffer.size() / 4));
  if (count == 0) return;
  // Binds just the filled floats; the shader counts from its binding's start.
  BufferRange range(buffer, uint64_t(offset) * 4, uint64_t(count) * 4);
  shader::FillPush push{binding_element_offset(rec.device().info(), Binding::Write, range), count,
                        value};
  const Pipeline& pipeline =
      rec.device().pipelines().get({"fill.comp", {Binding::Write}, {}, sizeof(push)});
  uint32_t groups = std::min<uint32_t>((count + 255) / 256, 1024);
  rec.dispatch(pipeline, {range}, {groups}, push, "fill");
}

}  // namespace vkg
