#include "runtime/descriptors.h"

#include <algorithm>
#include <stdexcept>

#include "runtime/device.h"
#include "runtime/error.h"

namespace vkg {
namespace {

constexpr uint32_t kSetsPerPool = 256;

bool texel_binding(Binding kind) {
  return kind == Binding::TexelFloat || kind == Binding::TexelFloat4;
}

// The bytes a texel view on a CPU driver spans: at least `bytes`, grown where it fits so
// that bits 8-15 of its size are not all zero. Lavapipe (Mesa 22) takes a buffer view's
// "level zero only" flag, part of the key it compiles a pipeline variant under, from those
// bits (the view's size shares a union with a texture's mip levels), so a view of under 256
// bytes or of 64 KiB plus a few would cost a second compile of a pipeline that has run with
// others (2.2 s for the 16x16 GEMM tile; measured one compile instead of four in four GEMM
// conformance cases of one pipeline). Growing a read-only view only widens the range the
// recorder orders the command by.
VkDeviceSize lavapipe_view_bytes(VkDeviceSize bytes, VkDeviceSize room) {
  if ((bytes >> 8) & 0xff) return bytes;
  VkDeviceSize grown = (bytes | 0xff) + 1;
  return grown <= room ? grown : bytes;
}

}  // namespace

BindingExtent binding_extent(const DeviceInfo& info, Binding kind, const BufferRange& range) {
  VkDeviceSize end = range.offset + range.size;
  if (!texel_binding(kind)) {
    VkDeviceSize alignment = std::max<VkDeviceSize>(info.min_storage_buffer_offset_alignment, 4);
    VkDeviceSize begin = range.offset / alignment * alignment;
    return {begin, std::max(end, begin + 4)};
  }
  VkDeviceSize texel = kind == Binding::TexelFloat4 ? 16 : 4;
  VkDeviceSize alignment = std::max<VkDeviceSize>(info.min_texel_buffer_offset_alignment, 16);
  VkDeviceSize begin = range.offset / alignment * alignment;
  VkDeviceSize texels = std::max<VkDeviceSize>((end - begin + texel - 1) / texel, 1);
  VkDeviceSize whole = (range.buffer->capacity() - begin) / texel;  // whole texels to the end
  VkDeviceSize bytes = std::min(texels, std::max<VkDeviceSize>(whole, 1)) * texel;
  if (info.type == VK_PHYSICAL_DEVICE_TYPE_CPU) bytes = lavapipe_view_bytes(bytes, whole * texel);
  return {begin, begin + bytes};
}

uint32_t binding_element_offset(const DeviceInfo& info, Binding kind, const BufferRange& range) {
  return static_cast<uint32_t>((range.offset - binding_extent(info, kind, range).begin) / 4);
}

void require_binding_count(const std::string& shader, std::span<const Binding> kinds,
                           std::span<const BufferRange> buffers) {
  if (buffers.size() != kinds.size())
    throw std::invalid_argument(shader + ": " + std::to_string(buffers.size()) +
                                " buffers given for " + std::to_string(kinds.size()) + " bindings");
}

DescriptorSets::~DescriptorSets() {
  for (VkDescriptorPool pool : pools_) vkDestroyDescriptorPool(device_.handle(), pool, nullptr);
}

VkDescriptorSet DescriptorSets::allocate(VkDescriptorSetLayout layout) {
  VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  info.descriptorSetCount = 1;
  info.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  if (!pools_.empty()) {
    info.descriptorPool = pools_.back();
    VkResult result = vkAllocateDescriptorSets(device_.handle(), &info, &set);
    if (result == VK_SUCCESS) return set;
    if (result != VK_ERROR_OUT_OF_POOL_MEMORY && result != VK_ERROR_FRAGMENTED_POOL)
      vk_check(result, "vkAllocateDescriptorSets");
  }
  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerPool * 8},
                                  {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kSetsPerPool * 8}};
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = kSetsPerPool;
  pool_info.poolSizeCount = 2;
  pool_info.pPoolSizes = sizes;
  VkDescriptorPool pool;
  VKG_VK(vkCreateDescriptorPool, device_.handle(), &pool_info, nullptr, &pool);
  pools_.push_back(pool);
  info.descriptorPool = pool;
  VKG_VK(vkAllocateDescriptorSets, device_.handle(), &info, &set);
  return set;
}

BoundSet DescriptorSets::write(VkDescriptorSetLayout layout, std::span<const Binding> kinds,
                               std::span<const BufferRange> buffers, BindingScope scope,
                               Stage stage, const std::string& shader) {
  const DeviceInfo& info = device_.info();
  BoundSet bound{allocate(layout), {}};
  std::vector<VkDescriptorBufferInfo> infos(buffers.size());
  std::vector<VkBufferView> views(buffers.size());
  std::vector<VkWriteDescriptorSet> writes(buffers.size());
  for (uint32_t i = 0; i < buffers.size(); ++i) {
    const BufferRange& r = buffers[i];
    Binding kind = kinds[i];
    if (!r.buffer->valid())
      throw std::invalid_argument(shader + ": binding " + std::to_string(i) +
                                  " is an empty buffer");
    if (r.offset % 4 || r.offset + r.size > r.buffer->size())
      throw std::out_of_range(shader + ": binding " + std::to_string(i) +
                              " range overruns its buffer or is not 4-byte aligned");
    // The bytes the descriptor covers, and the bytes the command is ordered by.
    BindingExtent bound_bytes{0, texel_binding(kind) ? r.buffer->capacity() : r.buffer->size()},
        tracked{r.offset, r.offset + r.size};
    if (scope == BindingScope::Extent) bound_bytes = tracked = binding_extent(info, kind, r);
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = bound.set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    if (texel_binding(kind)) {
      views[i] = r.buffer->texel_view(
          kind == Binding::TexelFloat ? VK_FORMAT_R32_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT,
          bound_bytes.begin, bound_bytes.end - bound_bytes.begin);
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
      writes[i].pTexelBufferView = &views[i];
    } else {
      if (bound_bytes.end - bound_bytes.begin > info.max_storage_buffer_range)
        throw std::invalid_argument(shader + ": binding " + std::to_string(i) + " spans " +
                                    std::to_string(bound_bytes.end - bound_bytes.begin) +
                                    " bytes, over the device's storage buffer range of " +
                                    std::to_string(info.max_storage_buffer_range));
      infos[i] = {r.buffer->handle(), bound_bytes.begin, bound_bytes.end - bound_bytes.begin};
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[i].pBufferInfo = &infos[i];
    }
    bound.accesses.push_back(
        {resource_id(r.buffer->handle()), tracked.begin, tracked.end, binding_writes(kind), stage});
  }
  vkUpdateDescriptorSets(device_.handle(), uint32_t(writes.size()), writes.data(), 0, nullptr);
  return bound;
}

}  // namespace vkg
