#pragma once
// The commands a Recording holds: each kind its own type that encodes itself into a command
// buffer, and the part every command shares (its label for timings, the barrier before it).
// They hold only what encoding needs; validation and hazard tracking happen when the
// recording adds them (runtime/recorder.h).
#include <vulkan/vulkan.h>

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "runtime/graphics_pipeline.h"
#include "runtime/image.h"
#include "runtime/pipeline.h"
#include "runtime/render_pass.h"

namespace vkg {

struct Groups {
  uint32_t x = 1, y = 1, z = 1;
};

// What encoding carries from one command to the next.
struct EncodeState {
  // The compute pipeline bound last, so a run of one kernel's dispatches binds it once.
  const Pipeline* compute = nullptr;
};

struct DispatchCommand {
  const Pipeline* pipeline;
  VkDescriptorSet set;
  std::array<uint8_t, 128> push{};
  uint32_t push_bytes = 0;
  Groups groups;
  void encode(VkCommandBuffer cmd, EncodeState& state) const;
};

struct CopyCommand {
  VkBuffer src, dst;
  VkBufferCopy region;
  void encode(VkCommandBuffer cmd, EncodeState&) const;
};

struct FillCommand {
  VkBuffer dst;
  VkDeviceSize offset, bytes;
  uint32_t word;
  void encode(VkCommandBuffer cmd, EncodeState&) const;
};

// One render pass over `target` that clears and draws `index_count` indices.
struct DrawCommand {
  const GraphicsPipeline* pipeline;
  const RenderTarget* target;
  VkDescriptorSet set;
  VkBuffer indices;
  uint32_t index_count;
  std::array<float, 4> clear;
  VkRect2D area;  // the render area and scissor
  void encode(VkCommandBuffer cmd, EncodeState&) const;
};

// `region` of a single-sampled colour image (in TRANSFER_SRC_OPTIMAL) into `dst` laid out as
// the whole image from `dst_offset`.
struct ImageCopyCommand {
  const Image* src;
  VkRect2D region;
  VkBuffer dst;
  VkDeviceSize dst_offset;
  void encode(VkCommandBuffer cmd, EncodeState&) const;
};

// The barrier before a command, as runtime/hazards.h decided it, with its layout transitions
// resolved to the images.
struct CommandBarrier {
  VkPipelineStageFlags src_stages, dst_stages;
  VkAccessFlags src_access, dst_access;
  std::vector<VkImageMemoryBarrier> images;
  void encode(VkCommandBuffer cmd) const;
};

using CommandBody =
    std::variant<DispatchCommand, CopyCommand, FillCommand, DrawCommand, ImageCopyCommand>;

struct Command {
  std::string label;
  std::optional<CommandBarrier> barrier;
  CommandBody body;
  // The barrier, then the command.
  void encode(VkCommandBuffer cmd, EncodeState& state) const;
};

}  // namespace vkg
