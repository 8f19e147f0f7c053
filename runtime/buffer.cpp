#include "runtime/buffer.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "runtime/device.h"
#include "runtime/error.h"
#include "runtime/submit.h"

namespace vkg {
namespace {

constexpr VkBufferUsageFlags kUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
    VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
    VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
    VK_BUFFER_USAGE_INDEX_BUFFER_BIT;

uint32_t texel_size(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32_UINT:
      return 4;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
      return 16;
    default:
      throw std::invalid_argument("texel_view: unsupported format");
  }
}

void check_range(VkDeviceSize size, VkDeviceSize bytes, VkDeviceSize offset, const char* what) {
  if (offset > size || bytes > size - offset)
    throw std::out_of_range(std::string(what) + " of " + std::to_string(bytes) +
                            " bytes at offset " + std::to_string(offset) +
                            " overruns a buffer of " + std::to_string(size));
}

}  // namespace

Buffer::Buffer(Device& device, VkDeviceSize bytes, MemoryUse use) : device_(&device), size_(bytes) {
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = capacity(bytes);  // never empty, which Vulkan forbids
  info.usage = kUsage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkDeviceSize limit = device.info().max_allocation_size;
  if (limit && info.size > limit)
    throw std::runtime_error("a buffer of " + std::to_string(bytes) +
                             " bytes exceeds the device's largest allocation (" +
                             std::to_string(limit) + " bytes)");
  VKG_VK(vkCreateBuffer, device.handle(), &info, nullptr, &buffer_);
  try {
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device.handle(), buffer_, &req);
    allocation_ = device.allocator().allocate(req, use);
    VKG_VK(vkBindBufferMemory, device.handle(), buffer_, allocation_.memory, allocation_.offset);
  } catch (...) {
    destroy();
    throw;
  }
}

Buffer::~Buffer() {
  destroy();
}

Buffer::Buffer(Buffer&& other) noexcept {
  *this = std::move(other);
}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    destroy();
    device_ = std::exchange(other.device_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    size_ = std::exchange(other.size_, 0);
    allocation_ = std::exchange(other.allocation_, Allocation{});
    views_ = std::move(other.views_);
    other.views_.clear();
  }
  return *this;
}

void Buffer::destroy() {
  if (!device_) return;
  for (auto& [key, view] : views_) vkDestroyBufferView(device_->handle(), view, nullptr);
  views_.clear();
  if (buffer_) vkDestroyBuffer(device_->handle(), buffer_, nullptr);
  device_->allocator().release(allocation_);
  buffer_ = VK_NULL_HANDLE;
  allocation_ = {};
  device_ = nullptr;
}

void* Buffer::data() const {
  if (!allocation_.mapped) throw std::logic_error("Buffer::data: buffer is not host-visible");
  return allocation_.mapped;
}

void Buffer::upload(const void* src, VkDeviceSize bytes, VkDeviceSize offset) {
  check_range(size_, bytes, offset, "upload");
  if (bytes == 0) return;
  if (mapped()) {
    std::memcpy(static_cast<char*>(allocation_.mapped) + offset, src, bytes);
    return;
  }
  Buffer staging(*device_, bytes, MemoryUse::Host);
  std::memcpy(staging.data(), src, bytes);
  submit_once(*device_, [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, offset, bytes};
    vkCmdCopyBuffer(cmd, staging.handle(), buffer_, 1, &region);
  });
}

void Buffer::download(void* dst, VkDeviceSize bytes, VkDeviceSize offset) const {
  check_range(size_, bytes, offset, "download");
  if (bytes == 0) return;
  if (mapped()) {
    std::memcpy(dst, static_cast<const char*>(allocation_.mapped) + offset, bytes);
    return;
  }
  Buffer staging(*device_, bytes, MemoryUse::Host);
  submit_once(*device_, [&](VkCommandBuffer cmd) {
    VkBufferCopy region{offset, 0, bytes};
    vkCmdCopyBuffer(cmd, buffer_, staging.handle(), 1, &region);
    VkMemoryBarrier to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                         &to_host, 0, nullptr, 0, nullptr);
  });
  std::memcpy(dst, staging.data(), bytes);
}

VkBufferView Buffer::texel_view(VkFormat format, VkDeviceSize offset, VkDeviceSize bytes) const {
  auto key = std::make_tuple(format, offset, bytes);
  if (auto it = views_.find(key); it != views_.end()) return it->second;
  uint32_t texel = texel_size(format);
  VkDeviceSize alignment =
      std::max<VkDeviceSize>(device_->info().min_texel_buffer_offset_alignment, 1);
  const VkDeviceSize held = capacity();
  if (offset % alignment || offset > held)
    throw std::invalid_argument("texel_view: offset " + std::to_string(offset) +
                                " is not a multiple of the device's texel-buffer alignment " +
                                std::to_string(alignment) + " inside a buffer of " +
                                std::to_string(held) + " bytes");
  if (bytes == VK_WHOLE_SIZE) bytes = (held - offset) / texel * texel;
  check_range(held, bytes, offset, "texel_view");
  VkDeviceSize texels = std::max<VkDeviceSize>(bytes / texel, 1);
  if (bytes % texel)
    throw std::invalid_argument("texel_view: " + std::to_string(bytes) +
                                " bytes is not a whole number of texels");
  if (texels > device_->info().max_texel_buffer_elements)
    throw std::runtime_error("a texel view of " + std::to_string(bytes) +
                             " bytes exceeds the device's texel buffer limit of " +
                             std::to_string(device_->info().max_texel_buffer_elements) +
                             " elements");
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = buffer_;
  info.format = format;
  info.offset = offset;
  info.range = texels * texel;
  VkBufferView view;
  VKG_VK(vkCreateBufferView, device_->handle(), &info, nullptr, &view);
  views_[key] = view;
  return view;
}

}  // namespace vkg
