#pragma once
// The Vulkan instance, with the Khronos validation layer when VKG_VALIDATION is set and the
// layer is installed ("1" or "sync": core and synchronization validation; "core": core only).
// Validation messages are kept and counted (hazards as errors) so tests can fail on them.
#include <vulkan/vulkan.h>

#include <mutex>
#include <string>
#include <vector>

namespace vkg {

class Instance {
 public:
  Instance();
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance handle() const { return instance_; }
  std::vector<VkPhysicalDevice> physical_devices() const;

  bool validation_enabled() const { return messenger_ != VK_NULL_HANDLE; }
  bool sync_validation_enabled() const { return validation_enabled() && sync_validation_; }
  size_t validation_error_count() const;
  std::vector<std::string> validation_messages() const;

 private:
  static VkBool32 VKAPI_PTR on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                       VkDebugUtilsMessageTypeFlagsEXT types,
                                       const VkDebugUtilsMessengerCallbackDataEXT* data,
                                       void* self);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  bool sync_validation_ = false;
  mutable std::mutex mutex_;
  std::vector<std::string> messages_;
  size_t error_count_ = 0;
};

}  // namespace vkg
