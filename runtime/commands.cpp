#include "runtime/commands.h"

#include <cstring>

namespace vkg {

void DispatchCommand::encode(VkCommandBuffer cmd, EncodeState& state) const {
  if (state.compute != pipeline) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline->handle());
    state.compute = pipeline;
  }
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline->layout(), 0, 1, &set, 0,
                          nullptr);
  if (push_bytes)
    vkCmdPushConstants(cmd, pipeline->layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes,
                       push.data());
  vkCmdDispatch(cmd, groups.x, groups.y, groups.z);
}

void CopyCommand::encode(VkCommandBuffer cmd, EncodeState&) const {
  vkCmdCopyBuffer(cmd, src, dst, 1, &region);
}

void FillCommand::encode(VkCommandBuffer cmd, EncodeState&) const {
  vkCmdFillBuffer(cmd, dst, offset, bytes, word);
}

void DrawCommand::encode(VkCommandBuffer cmd, EncodeState&) const {
  VkClearValue clears[3]{};
  std::memcpy(clears[0].color.float32, clear.data(), sizeof(float) * 4);
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = target->render_pass();
  begin.framebuffer = target->framebuffer();
  begin.renderArea = area;
  begin.clearValueCount = target->resolve() ? 3 : 2;
  begin.pClearValues = clears;
  vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline->handle());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline->layout(), 0, 1, &set, 0,
                          nullptr);
  VkViewport viewport{0, 0, float(target->width()), float(target->height()), 0, 1};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &area);
  vkCmdBindIndexBuffer(cmd, indices, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, index_count, 1, 0, 0, 0);
  vkCmdEndRenderPass(cmd);
}

void ImageCopyCommand::encode(VkCommandBuffer cmd, EncodeState&) const {
  VkBufferImageCopy copy{};
  copy.bufferOffset =
      dst_offset + (VkDeviceSize(region.offset.y) * src->width() + VkDeviceSize(region.offset.x)) *
                       src->texel_bytes();
  copy.bufferRowLength = src->width();
  copy.imageSubresource = {src->aspect(), 0, 0, 1};
  copy.imageOffset = {region.offset.x, region.offset.y, 0};
  copy.imageExtent = {region.extent.width, region.extent.height, 1};
  vkCmdCopyImageToBuffer(cmd, src->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst, 1, &copy);
}

void CommandBarrier::encode(VkCommandBuffer cmd) const {
  VkMemoryBarrier memory{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  memory.srcAccessMask = src_access;
  memory.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(cmd, src_stages, dst_stages, 0, 1, &memory, 0, nullptr,
                       uint32_t(images.size()), images.data());
}

void Command::encode(VkCommandBuffer cmd, EncodeState& state) const {
  if (barrier) barrier->encode(cmd);
  std::visit([&](const auto& command) { command.encode(cmd, state); }, body);
}

}  // namespace vkg
