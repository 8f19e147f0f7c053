#pragma once
// The recorder's barrier decisions, apart from any device: given each command's buffer
// accesses and image uses in recording order, a HazardTracker says which commands need a
// barrier before them, with which stage and access masks, and which image layout transitions
// that barrier makes. Two reads of one buffer need no barrier; read-after-write,
// write-after-read and write-after-write on overlapping byte ranges get one (ranges are
// half-open, so one ending where another begins does not overlap). An image needs one when
// its layout changes or when a use involving a write meets an earlier pending use; the first
// use of an image transitions it from VK_IMAGE_LAYOUT_UNDEFINED (its old contents are
// dropped). Only Vulkan's types and constants are used, so this is tested without a device.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

namespace vkg {

// Where in the pipeline a command touches memory.
enum class Stage : uint8_t { Compute, Transfer, Graphics };

// What a render pass touches: the index buffer, the shaders that pull vertices, and the
// attachments.
inline constexpr VkPipelineStageFlags kGraphicsStages =
    VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
    VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
    VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
// Every stage a recorded command can run in. A barrier waits on the stages of the accesses
// pending before it and blocks all of these after it: it then orders every later command,
// whatever its kind, after everything before it, which is what lets the tracker forget the
// pending accesses. (Blocking only the next command's stages would leave e.g. a copy after
// two dispatches unordered against the first dispatch's write.)
inline constexpr VkPipelineStageFlags kTrackedStages =
    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT | kGraphicsStages;
inline constexpr VkAccessFlags kAllWrites =
    VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT |
    VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;

// The pipeline stages a command of `stage` runs in.
VkPipelineStageFlags stage_flags(Stage stage);
// The writes the stages in `stages` can make (what a barrier must make available).
VkAccessFlags writes_of(VkPipelineStageFlags stages);
// Every access the stages in `stages` can make (what a barrier must make visible).
VkAccessFlags accesses_of(VkPipelineStageFlags stages);

// Buffers and images are named by any 64-bit id that is the same for every command touching
// the resource: the recorder passes resource_id of the Vulkan handle.
template <typename Handle>
uint64_t resource_id(Handle handle) {
  return reinterpret_cast<uint64_t>(handle);
}

struct BufferAccess {
  uint64_t buffer;
  VkDeviceSize begin, end;  // bytes [begin, end)
  bool write;
  Stage stage;
};
struct ImageUse {
  uint64_t image;
  VkImageLayout layout;  // the layout the command needs the image in
  bool write;
  Stage stage;
};
struct LayoutTransition {
  uint64_t image;
  VkImageLayout from, to;
};

// A barrier before a command. It makes every write of `src_stages` visible to every access of
// `dst_stages` (always kTrackedStages) and moves the images in `transitions` to the layouts
// the command needs. With nothing pending to wait for (only a layout to change), it waits on
// all commands with no access mask: the previous submit's work, which the command buffer's
// opening barrier has already made visible.
struct Barrier {
  VkPipelineStageFlags src_stages = 0, dst_stages = 0;
  VkAccessFlags src_access = 0, dst_access = 0;
  std::vector<LayoutTransition> transitions;
};

class HazardTracker {
 public:
  // Takes the next command's accesses and uses; returns the barrier it needs first, if any.
  std::optional<Barrier> add(std::span<const BufferAccess> buffers,
                             std::span<const ImageUse> images = {});
  size_t barrier_count() const { return barriers_; }
  // The layout `image` is in after the commands added so far (UNDEFINED if none used it).
  VkImageLayout layout(uint64_t image) const;

 private:
  struct PendingImage {
    uint64_t image;
    bool write;
    Stage stage;
  };
  bool needs_barrier(std::span<const BufferAccess> buffers, std::span<const ImageUse> images) const;

  std::vector<BufferAccess> pending_;  // accesses since the last barrier
  std::vector<PendingImage> pending_images_;
  std::map<uint64_t, VkImageLayout> layouts_;  // each image's layout at the end so far
  size_t barriers_ = 0;
};

}  // namespace vkg
