#pragma once
// Every failing Vulkan call becomes a VulkanError naming the call and the result.
#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace vkg {

const char* vk_result_name(VkResult result);
// What the result means to a user, " (...)", or "" for the others.
const char* vk_result_hint(VkResult result);

class VulkanError : public std::runtime_error {
 public:
  VulkanError(const char* call, VkResult result)
      : std::runtime_error(std::string(call) + " failed: " + vk_result_name(result) +
                           vk_result_hint(result)),
        result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

inline void vk_check(VkResult result, const char* call) {
  if (result != VK_SUCCESS) throw VulkanError(call, result);
}

}  // namespace vkg

// VKG_VK(vkAllocateMemory, device, &info, nullptr, &memory) throws
// "vkAllocateMemory failed: VK_ERROR_OUT_OF_DEVICE_MEMORY".
#define VKG_VK(fn, ...) ::vkg::vk_check(fn(__VA_ARGS__), #fn)
