#pragma once
// The chosen physical device, its logical device and its one compute+graphics queue.
// Choice: discrete > integrated > virtual > CPU, unless VKG_DEVICE=<index|name substring>;
// the ranks of an MPI job on one machine take the devices of that kind in turn (local_rank()).
#include <vulkan/vulkan.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "runtime/instance.h"

namespace vkg {

class Allocator;
class PipelineCache;
struct TileProfile;

struct DeviceInfo {
  uint32_t index = 0;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t api_version = 0;
  uint32_t driver_version = 0;
  uint32_t vendor_id = 0;
  uint32_t subgroup_size = 0;
  uint32_t max_shared_memory = 0;
  std::array<uint32_t, 3> max_workgroup_size{};
  uint32_t max_workgroup_invocations = 0;
  uint32_t max_storage_buffer_range = 0;
  uint32_t max_texel_buffer_elements = 0;
  uint32_t max_push_constants = 0;
  VkDeviceSize max_allocation_size = 0;
  VkDeviceSize min_storage_buffer_offset_alignment = 0;
  VkDeviceSize min_texel_buffer_offset_alignment = 0;
  float timestamp_period_ns = 0;
  bool timestamps = false;
  bool unified_memory = false;         // one memory type that is device-local and host-visible
  const TileProfile* tiles = nullptr;  // the register tiles its kernels take (tile_profile.h)

  std::string type_name() const;
  std::string api_version_string() const;
  std::string driver_version_string() const;
};

// Every device the loader reports, in enumeration order.
std::vector<DeviceInfo> list_devices(const Instance& instance);
// The index chosen by the rule above; throws a clear error when nothing matches.
uint32_t choose_device(const std::vector<DeviceInfo>& devices);
// This process's place among the ranks of an MPI job on its machine, as the launcher says
// (OMPI_COMM_WORLD_LOCAL_RANK, MPI_LOCALRANKID, SLURM_LOCALID); 0 outside a job.
uint32_t local_rank();

class Device {
 public:
  Device();
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  VkDevice handle() const { return device_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  VkCommandPool command_pool() const { return command_pool_; }
  const DeviceInfo& info() const { return info_; }
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_; }
  Instance& instance() { return *instance_; }
  Allocator& allocator() { return *allocator_; }
  PipelineCache& pipelines() { return *pipelines_; }

  // Validation errors reported so far (0 when validation is off).
  size_t validation_errors() const { return instance_->validation_error_count(); }

 private:
  std::unique_ptr<Instance> instance_;
  DeviceInfo info_;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memory_{};
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  std::unique_ptr<Allocator> allocator_;
  std::unique_ptr<PipelineCache> pipelines_;
};

}  // namespace vkg
