#include "runtime/hazards.h"

namespace vkg {
namespace {

constexpr VkPipelineStageFlags kShaderStages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                                               VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                                               VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
constexpr VkPipelineStageFlags kDepthStages =
    VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;

}  // namespace

VkPipelineStageFlags stage_flags(Stage stage) {
  switch (stage) {
    case Stage::Compute:
      return VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    case Stage::Transfer:
      return VK_PIPELINE_STAGE_TRANSFER_BIT;
    case Stage::Graphics:
      return kGraphicsStages;
  }
  return VK_PIPELINE_STAGE_ALL_COMMANDS_BIT;
}

VkAccessFlags writes_of(VkPipelineStageFlags stages) {
  VkAccessFlags a = 0;
  if (stages & kShaderStages) a |= VK_ACCESS_SHADER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_TRANSFER_BIT) a |= VK_ACCESS_TRANSFER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT)
    a |= VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  if (stages & kDepthStages) a |= VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  return a;
}

VkAccessFlags accesses_of(VkPipelineStageFlags stages) {
  VkAccessFlags a = 0;
  if (stages & kShaderStages) a |= VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_TRANSFER_BIT)
    a |= VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_VERTEX_INPUT_BIT) a |= VK_ACCESS_INDEX_READ_BIT;
  if (stages & VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT)
    a |= VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  if (stages & kDepthStages)
    a |= VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  return a;
}

VkImageLayout HazardTracker::layout(uint64_t image) const {
  auto it = layouts_.find(image);
  return it == layouts_.end() ? VK_IMAGE_LAYOUT_UNDEFINED : it->second;
}

bool HazardTracker::needs_barrier(std::span<const BufferAccess> buffers,
                                  std::span<const ImageUse> images) const {
  for (const ImageUse& u : images) {
    if (layout(u.image) != u.layout) return true;
    for (const PendingImage& p : pending_images_)
      if (p.image == u.image && (p.write || u.write)) return true;
  }
  for (const BufferAccess& a : buffers)
    for (const BufferAccess& p : pending_)
      if (a.buffer == p.buffer && a.begin < p.end && p.begin < a.end && (a.write || p.write))
        return true;
  return false;
}

std::optional<Barrier> HazardTracker::add(std::span<const BufferAccess> buffers,
                                          std::span<const ImageUse> images) {
  std::optional<Barrier> barrier;
  if (needs_barrier(buffers, images)) {
    barrier.emplace();
    for (const BufferAccess& p : pending_) barrier->src_stages |= stage_flags(p.stage);
    for (const PendingImage& p : pending_images_) barrier->src_stages |= stage_flags(p.stage);
    if (barrier->src_stages == 0) {
      barrier->src_stages = VK_PIPELINE_STAGE_ALL_COMMANDS_BIT;
    } else {
      barrier->src_access = writes_of(barrier->src_stages);
    }
    barrier->dst_stages = kTrackedStages;
    barrier->dst_access = accesses_of(kTrackedStages);
    pending_.clear();
    pending_images_.clear();
    ++barriers_;
  }
  pending_.insert(pending_.end(), buffers.begin(), buffers.end());
  for (const ImageUse& u : images) {
    pending_images_.push_back({u.image, u.write, u.stage});
    VkImageLayout& current = layouts_.try_emplace(u.image, VK_IMAGE_LAYOUT_UNDEFINED).first->second;
    if (current == u.layout) continue;
    // A layout change always needs a barrier (needs_barrier said so), so `barrier` is set.
    barrier->transitions.push_back({u.image, current, u.layout});
    current = u.layout;
  }
  return barrier;
}

}  // namespace vkg
