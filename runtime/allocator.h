#pragma once
// Device memory sub-allocated from large blocks (first fit, per memory type); requests
// bigger than a quarter block get a block of their own. Host-visible blocks stay mapped.
#include <vulkan/vulkan.h>

#include <map>
#include <vector>

namespace vkg {

class Device;

enum class MemoryUse {
  Device,  // GPU-resident; also mapped where the device's memory is unified (lavapipe)
  Host,    // host-visible and mapped: staging and read-back
};

struct Allocation {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // at `offset`, or null
  uint32_t memory_type = 0;
  uint32_t block = 0;
};

class Allocator {
 public:
  explicit Allocator(Device& device);
  ~Allocator();
  Allocator(const Allocator&) = delete;
  Allocator& operator=(const Allocator&) = delete;

  Allocation allocate(const VkMemoryRequirements& requirements, MemoryUse use);
  void release(const Allocation& allocation);

  VkDeviceSize bytes_in_use() const { return in_use_; }
  size_t block_count() const;

  static constexpr VkDeviceSize kBlockSize = VkDeviceSize(64) << 20;

 private:
  struct Block {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;
    bool dedicated = false;                     // holds one large buffer; freed when that goes
    std::map<VkDeviceSize, VkDeviceSize> free;  // offset -> size, coalesced
  };

  uint32_t choose_type(uint32_t type_bits, MemoryUse use) const;
  Block new_block(uint32_t type, VkDeviceSize size);

  Device& device_;
  std::vector<std::vector<Block>> blocks_;  // per memory type
  VkDeviceSize in_use_ = 0;
};

}  // namespace vkg
