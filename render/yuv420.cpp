#include "render/yuv420.h"

#include <stdexcept>
#include <string>

#include "render/reference/yuv420.h"
#include "runtime/device.h"
#include "shaders/common/yuv420_push.h"

namespace vkg::render {

void record_rgba_to_yuv420(Recording& rec, const BufferRange& src, const BufferRange& dst,
                           uint32_t width, uint32_t height, PixelRect area) {
  std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (!gpu_yuv420_size(width, height))
    throw std::invalid_argument("rgba_to_yuv420: a " + size +
                                " frame (the width must be a multiple of 8, the height even)");
  if (uint64_t(area.x) + area.width > width || uint64_t(area.y) + area.height > height)
    throw std::invalid_argument("rgba_to_yuv420: the area leaves the " + size + " frame");
  if (src.size < uint64_t(width) * height * 4 || dst.size < reference::yuv420_bytes(width, height))
    throw std::invalid_argument("rgba_to_yuv420: buffers too small for a " + size + " frame");
  if (area.empty()) return;
  uint32_t first_block = area.x / 8, end_block = (area.x + area.width + 7) / 8;
  uint32_t first_pair = area.y / 2, end_pair = (area.y + area.height + 1) / 2;
  const DeviceInfo& info = rec.device().info();
  shader::Yuv420Push push{width,
                          height,
                          first_block,
                          end_block - first_block,
                          first_pair,
                          end_pair - first_pair,
                          binding_element_offset(info, Binding::Read, src),
                          binding_element_offset(info, Binding::Write, dst)};
  const Pipeline& pipeline = rec.device().pipelines().get(
      {"rgba_to_yuv420.comp", {Binding::Read, Binding::Write}, {}, sizeof(push)});
  rec.dispatch(pipeline, {src, dst}, {(push.blocks + 15) / 16, (push.pairs + 3) / 4}, push,
               "rgba_to_yuv420");
}

}  // namespace vkg::render
