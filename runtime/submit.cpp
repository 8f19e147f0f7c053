#include "runtime/submit.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "runtime/device.h"
#include "runtime/error.h"
#include "runtime/fault.h"

namespace vkg {

std::chrono::nanoseconds gpu_timeout() {
  double seconds = 600;
  if (const char* value = std::getenv("VKG_GPU_TIMEOUT")) seconds = std::atof(value);
  if (seconds <= 0) seconds = 600;
  return std::chrono::nanoseconds(static_cast<int64_t>(seconds * 1e9));
}

void submit_and_wait(Device& device, VkCommandBuffer cmd, const char* what) {
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence;
  VKG_VK(vkCreateFence, device.handle(), &fence_info, nullptr, &fence);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  VkResult result = injected_fault(Fault::Submit);
  if (result == VK_SUCCESS) result = vkQueueSubmit(device.queue(), 1, &submit, fence);
  if (result == VK_SUCCESS) {
    auto timeout = gpu_timeout();
    result = vkWaitForFences(device.handle(), 1, &fence, VK_TRUE,
                             static_cast<uint64_t>(timeout.count()));
    if (result == VK_TIMEOUT) {
      vkDestroyFence(device.handle(), fence, nullptr);
      throw std::runtime_error(std::string(what) + ": the GPU did not finish within " +
                               std::to_string(timeout.count() / 1000000000) +
                               " s (hang? raise VKG_GPU_TIMEOUT for very long work)");
    }
  }
  vkDestroyFence(device.handle(), fence, nullptr);
  vk_check(result, what);
}

void submit_once(Device& device, const std::function<void(VkCommandBuffer)>& record) {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = device.command_pool();
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd;
  VKG_VK(vkAllocateCommandBuffers, device.handle(), &alloc, &cmd);
  struct Free {
    Device& d;
    VkCommandBuffer c;
    ~Free() { vkFreeCommandBuffers(d.handle(), d.command_pool(), 1, &c); }
  } free_cmd{device, cmd};
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VKG_VK(vkBeginCommandBuffer, cmd, &begin);
  // Queue order alone orders nothing: earlier submissions' reads and writes must be made to
  // finish (and their writes visible) before this command buffer's copies touch the memory.
  VkMemoryBarrier after_earlier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  after_earlier.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  after_earlier.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                       0, 1, &after_earlier, 0, nullptr, 0, nullptr);
  record(cmd);
  VKG_VK(vkEndCommandBuffer, cmd);
  submit_and_wait(device, cmd, "vkQueueSubmit (staging copy)");
}

}  // namespace vkg
