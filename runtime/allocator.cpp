#include "runtime/allocator.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>

#include "runtime/device.h"
#include "runtime/error.h"
#include "runtime/fault.h"

namespace vkg {
namespace {

VkDeviceSize align_up(VkDeviceSize value, VkDeviceSize alignment) {
  return (value + alignment - 1) / alignment * alignment;
}

std::string mib(VkDeviceSize bytes) {
  return std::to_string(bytes >> 20) + " MiB";
}

}  // namespace

Allocator::Allocator(Device& device)
    : device_(device), blocks_(device.memory_properties().memoryTypeCount) {}

Allocator::~Allocator() {
  for (auto& per_type : blocks_)
    for (Block& block : per_type)
      if (block.memory) vkFreeMemory(device_.handle(), block.memory, nullptr);
}

size_t Allocator::block_count() const {
  size_t n = 0;
  for (auto& per_type : blocks_)
    for (const Block& block : per_type) n += block.memory != VK_NULL_HANDLE;
  return n;
}

uint32_t Allocator::choose_type(uint32_t type_bits, MemoryUse use) const {
  const auto& memory = device_.memory_properties();
  constexpr VkMemoryPropertyFlags kMappable =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  // Preference lists, best first.
  std::vector<std::pair<VkMemoryPropertyFlags, VkMemoryPropertyFlags>>
      wanted;  // (required, avoided)
  if (use == MemoryUse::Host) {
    wanted = {{kMappable | VK_MEMORY_PROPERTY_HOST_CACHED_BIT, 0}, {kMappable, 0}};
  } else if (device_.info().unified_memory) {
    wanted = {{VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | kMappable, 0}};
  } else {
    // Avoid the small host-visible BAR window for bulk device data.
    wanted = {{VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT},
              {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0}};
  }
  for (auto [required, avoided] : wanted)
    for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
      VkMemoryPropertyFlags flags = memory.memoryTypes[i].propertyFlags;
      if ((type_bits & (1u << i)) && (flags & required) == required && !(flags & avoided)) return i;
    }
  throw std::runtime_error("no suitable Vulkan memory type for a buffer");
}

Allocator::Block Allocator::new_block(uint32_t type, VkDeviceSize size) {
  const auto& memory = device_.memory_properties();
  VkDeviceSize heap = memory.memoryHeaps[memory.memoryTypes[type].heapIndex].size;
  VkDeviceSize limit = device_.info().max_allocation_size;
  if (size > heap || (limit && size > limit))
    throw std::runtime_error("a buffer of " + mib(size) + " exceeds what the device allows (heap " +
                             mib(heap) + ", largest allocation " + mib(limit) + ")");
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.allocationSize = size;
  info.memoryTypeIndex = type;
  Block block;
  block.size = size;
  VkResult result = vkAllocateMemory(device_.handle(), &info, nullptr, &block.memory);
  if (result != VK_SUCCESS)
    throw std::runtime_error("vkAllocateMemory of " + mib(size) +
                             " failed: " + vk_result_name(result) + vk_result_hint(result));
  if (memory.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
    VKG_VK(vkMapMemory, device_.handle(), block.memory, 0, VK_WHOLE_SIZE, 0, &block.mapped);
  block.free[0] = size;
  return block;
}

Allocation Allocator::allocate(const VkMemoryRequirements& req, MemoryUse use) {
  if (VkResult fault = injected_fault(Fault::Allocation); fault != VK_SUCCESS)
    throw VulkanError("device memory allocation", fault);
  uint32_t type = choose_type(req.memoryTypeBits, use);
  auto& per_type = blocks_[type];
  VkDeviceSize size = align_up(req.size, 16);
  VkDeviceSize alignment = std::max<VkDeviceSize>(req.alignment, 16);

  auto take = [&](uint32_t index) -> std::optional<Allocation> {
    Block& block = per_type[index];
    for (auto it = block.free.begin(); it != block.free.end(); ++it) {
      VkDeviceSize start = align_up(it->first, alignment);
      VkDeviceSize end = it->first + it->second;
      if (start + size > end) continue;
      VkDeviceSize free_start = it->first;
      block.free.erase(it);
      if (start > free_start) block.free[free_start] = start - free_start;
      if (end > start + size) block.free[start + size] = end - (start + size);
      Allocation a;
      a.memory = block.memory;
      a.offset = start;
      a.size = size;
      a.mapped = block.mapped ? static_cast<char*>(block.mapped) + start : nullptr;
      a.memory_type = type;
      a.block = index;
      in_use_ += size;
      return a;
    }
    return std::nullopt;
  };

  if (size <= kBlockSize / 4) {
    for (uint32_t i = 0; i < per_type.size(); ++i)
      if (per_type[i].memory && !per_type[i].dedicated)
        if (auto a = take(i)) return *a;
  }
  VkDeviceSize block_size = size <= kBlockSize / 4 ? kBlockSize : size;
  Block block = new_block(type, block_size);
  block.dedicated = size > kBlockSize / 4;
  for (uint32_t i = 0; i < per_type.size(); ++i)
    if (!per_type[i].memory) {
      per_type[i] = std::move(block);
      return *take(i);
    }
  per_type.push_back(std::move(block));
  return *take(static_cast<uint32_t>(per_type.size() - 1));
}

void Allocator::release(const Allocation& a) {
  if (!a.memory) return;
  Block& block = blocks_[a.memory_type][a.block];
  in_use_ -= a.size;
  auto [it, inserted] = block.free.emplace(a.offset, a.size);
  if (auto next = std::next(it);
      next != block.free.end() && it->first + it->second == next->first) {
    it->second += next->second;
    block.free.erase(next);
  }
  if (it != block.free.begin()) {
    auto prev = std::prev(it);
    if (prev->first + prev->second == it->first) {
      prev->second += it->second;
      block.free.erase(it);
      it = prev;
    }
  }
  // A block of its own goes back to the driver as soon as it is empty.
  if (block.dedicated && it->first == 0 && it->second == block.size) {
    vkFreeMemory(device_.handle(), block.memory, nullptr);
    block = Block{};
  }
}

}  // namespace vkg
