#include "runtime/device.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "runtime/allocator.h"
#include "runtime/error.h"
#include "runtime/pipeline.h"
#include "runtime/tile_profile.h"

namespace vkg {
namespace {

int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

DeviceInfo describe(VkPhysicalDevice physical, uint32_t index) {
  VkPhysicalDeviceSubgroupProperties subgroup{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceMaintenance3Properties maintenance3{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
  subgroup.pNext = &maintenance3;
  VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props.pNext = &subgroup;
  vkGetPhysicalDeviceProperties2(physical, &props);
  const VkPhysicalDeviceLimits& limits = props.properties.limits;

  DeviceInfo info;
  info.index = index;
  info.name = props.properties.deviceName;
  info.type = props.properties.deviceType;
  info.api_version = props.properties.apiVersion;
  info.driver_version = props.properties.driverVersion;
  info.vendor_id = props.properties.vendorID;
  info.subgroup_size = subgroup.subgroupSize;
  info.max_shared_memory = limits.maxComputeSharedMemorySize;
  std::copy_n(limits.maxComputeWorkGroupSize, 3, info.max_workgroup_size.begin());
  info.max_workgroup_invocations = limits.maxComputeWorkGroupInvocations;
  info.max_storage_buffer_range = limits.maxStorageBufferRange;
  info.max_texel_buffer_elements = limits.maxTexelBufferElements;
  info.max_push_constants = limits.maxPushConstantsSize;
  info.max_allocation_size = maintenance3.maxMemoryAllocationSize;
  info.min_storage_buffer_offset_alignment = limits.minStorageBufferOffsetAlignment;
  info.min_texel_buffer_offset_alignment = limits.minTexelBufferOffsetAlignment;
  info.timestamp_period_ns = limits.timestampPeriod;
  info.timestamps = limits.timestampComputeAndGraphics;
  info.tiles = &choose_tile_profile(info.type);

  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(physical, &memory);
  // Unified: every device-local memory type can also be mapped coherently (CPU drivers,
  // most integrated GPUs). There the runtime maps device buffers and skips staging.
  constexpr VkMemoryPropertyFlags kMappable =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  bool any_device_local = false;
  bool all_mappable = true;
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    VkMemoryPropertyFlags flags = memory.memoryTypes[i].propertyFlags;
    if (!(flags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) continue;
    any_device_local = true;
    if ((flags & kMappable) != kMappable) all_mappable = false;
  }
  info.unified_memory = any_device_local && all_mappable;
  return info;
}

uint32_t compute_graphics_family(VkPhysicalDevice physical) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, families.data());
  constexpr VkQueueFlags kNeeded = VK_QUEUE_COMPUTE_BIT | VK_QUEUE_GRAPHICS_BIT;
  for (uint32_t i = 0; i < count; ++i)
    if ((families[i].queueFlags & kNeeded) == kNeeded) return i;
  throw std::runtime_error("the Vulkan device has no queue family with both compute and graphics");
}

}  // namespace

std::string DeviceInfo::type_name() const {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "CPU";
    default:
      return "other";
  }
}

std::string DeviceInfo::api_version_string() const {
  return std::to_string(VK_API_VERSION_MAJOR(api_version)) + "." +
         std::to_string(VK_API_VERSION_MINOR(api_version)) + "." +
         std::to_string(VK_API_VERSION_PATCH(api_version));
}

std::string DeviceInfo::driver_version_string() const {
  if (vendor_id == 0x10DE)  // NVIDIA packs 10.8.8.6 bits
    return std::to_string(driver_version >> 22) + "." +
           std::to_string((driver_version >> 14) & 0xff) + "." +
           std::to_string((driver_version >> 6) & 0xff);
  return std::to_string(VK_API_VERSION_MAJOR(driver_version)) + "." +
         std::to_string(VK_API_VERSION_MINOR(driver_version)) + "." +
         std::to_string(VK_API_VERSION_PATCH(driver_version));
}

std::vector<DeviceInfo> list_devices(const Instance& instance) {
  std::vector<DeviceInfo> devices;
  auto physical = instance.physical_devices();
  for (uint32_t i = 0; i < physical.size(); ++i) devices.push_back(describe(physical[i], i));
  return devices;
}

uint32_t local_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_RANK", "MPI_LOCALRANKID", "SLURM_LOCALID"}) {
    const char* value = std::getenv(name);
    if (value && *value && std::all_of(value, value + std::strlen(value), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        }))
      return uint32_t(std::strtoul(value, nullptr, 10));
  }
  return 0;
}

uint32_t choose_device(const std::vector<DeviceInfo>& devices) {
  if (devices.empty())
    throw std::runtime_error(
        "no Vulkan device found; install mesa-vulkan-drivers (the CPU driver lavapipe) or your "
        "GPU's Vulkan driver");
  const char* wanted = std::getenv("VKG_DEVICE");
  if (wanted && *wanted) {
    std::string want = wanted;
    bool numeric = std::all_of(want.begin(), want.end(), [](char c) { return std::isdigit(c); });
    for (const DeviceInfo& d : devices) {
      if (numeric ? std::to_string(d.index) == want
                  : lower(d.name).find(lower(want)) != std::string::npos)
        return d.index;
    }
    std::string have;
    for (const DeviceInfo& d : devices)
      have += (have.empty() ? "" : ", ") + std::to_string(d.index) + " '" + d.name + "'";
    throw std::runtime_error("VKG_DEVICE=" + want + " matches no Vulkan device (devices: " + have +
                             ")");
  }
  const DeviceInfo* best = nullptr;
  for (const DeviceInfo& d : devices) {
    if (d.api_version < VK_API_VERSION_1_2) continue;
    if (!best || type_rank(d.type) < type_rank(best->type)) best = &d;
  }
  if (!best) throw std::runtime_error("no Vulkan 1.2 device found; vkgesture needs Vulkan 1.2");
  // The ranks of a job on one machine (mpirun) take the devices of the best kind in turn;
  // with one device (lavapipe) they all share it.
  std::vector<uint32_t> alike;
  for (const DeviceInfo& d : devices)
    if (d.api_version >= VK_API_VERSION_1_2 && d.type == best->type) alike.push_back(d.index);
  return alike[local_rank() % alike.size()];
}

Device::Device() : instance_(std::make_unique<Instance>()) {
  auto devices = list_devices(*instance_);
  uint32_t chosen = choose_device(devices);
  info_ = devices[chosen];
  physical_ = instance_->physical_devices()[chosen];
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
  queue_family_ = compute_graphics_family(physical_);

  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = queue_family_;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue_info;
  VKG_VK(vkCreateDevice, physical_, &info, nullptr, &device_);
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool.queueFamilyIndex = queue_family_;
  VKG_VK(vkCreateCommandPool, device_, &pool, nullptr, &command_pool_);

  allocator_ = std::make_unique<Allocator>(*this);
  pipelines_ = std::make_unique<PipelineCache>(*this);
}

Device::~Device() {
  if (device_) vkDeviceWaitIdle(device_);
  pipelines_.reset();
  allocator_.reset();
  if (command_pool_) vkDestroyCommandPool(device_, command_pool_, nullptr);
  if (device_) vkDestroyDevice(device_, nullptr);
}

}  // namespace vkg
