#include "runtime/instance.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "runtime/error.h"
#include "runtime/keep_drivers_mapped.h"

namespace vkg {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

// VKG_VALIDATION: unset, empty or "0" is off; "core" is the core checks only; any other
// value ("1", "sync") adds synchronization validation, which reports hazards between
// commands that the recorder's barriers failed to order.
enum class Validation { Off, Core, Sync };

Validation validation_from_env() {
  const char* value = std::getenv("VKG_VALIDATION");
  if (!value || !*value || std::string_view(value) == "0") return Validation::Off;
  if (std::string_view(value) == "core") return Validation::Core;
  return Validation::Sync;
}

// Synchronization hazards are errors to this project whatever severity the layer gives them.
bool is_hazard(const VkDebugUtilsMessengerCallbackDataEXT* data) {
  return data && data->pMessageIdName &&
         std::string_view(data->pMessageIdName).starts_with("SYNC-");
}

bool layer_available(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (auto& layer : layers)
    if (std::strcmp(layer.layerName, name) == 0) return true;
  return false;
}

}  // namespace

Instance::Instance() {
  Validation mode = validation_from_env();
  if (mode != Validation::Off && !layer_available(kValidationLayer)) {
    std::fprintf(
        stderr,
        "warning: VKG_VALIDATION is set but %s is not installed (vulkan-validationlayers)\n",
        kValidationLayer);
    mode = Validation::Off;
  }
  bool validate = mode != Validation::Off;
  sync_validation_ = mode == Validation::Sync;

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "vkgesture";
  app.apiVersion = VK_API_VERSION_1_2;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  VkDebugUtilsMessengerCreateInfoEXT messenger_info{
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                   VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = &Instance::on_message;
  messenger_info.pUserData = this;
  if (validate) {
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkValidationFeatureEnableEXT sync_feature =
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = &sync_feature;
  if (validate) info.pNext = &messenger_info;  // also covers instance creation itself
  if (sync_validation_) {
    features.pNext = info.pNext;
    info.pNext = &features;
  }
  VkResult result = vkCreateInstance(&info, nullptr, &instance_);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw std::runtime_error(
        "no Vulkan driver found (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER); "
        "install mesa-vulkan-drivers for the CPU driver lavapipe, or your GPU's driver");
  vk_check(result, "vkCreateInstance");
  keep_drivers_mapped();

  if (validate) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (create) VKG_VK(create, instance_, &messenger_info, nullptr, &messenger_);
  }
}

Instance::~Instance() {
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

std::vector<VkPhysicalDevice> Instance::physical_devices() const {
  uint32_t count = 0;
  VKG_VK(vkEnumeratePhysicalDevices, instance_, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  VKG_VK(vkEnumeratePhysicalDevices, instance_, &count, devices.data());
  devices.resize(count);
  return devices;
}

size_t Instance::validation_error_count() const {
  std::lock_guard lock(mutex_);
  return error_count_;
}

std::vector<std::string> Instance::validation_messages() const {
  std::lock_guard lock(mutex_);
  return messages_;
}

VkBool32 VKAPI_PTR Instance::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                        VkDebugUtilsMessageTypeFlagsEXT,
                                        const VkDebugUtilsMessengerCallbackDataEXT* data,
                                        void* user) {
  auto* self = static_cast<Instance*>(user);
  bool error = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) || is_hazard(data);
  std::string text = (error ? "validation error: " : "validation warning: ") +
                     std::string(data && data->pMessage ? data->pMessage : "");
  std::fprintf(stderr, "%s\n", text.c_str());
  std::lock_guard lock(self->mutex_);
  if (error) ++self->error_count_;
  self->messages_.push_back(std::move(text));
  return VK_FALSE;
}

}  // namespace vkg
