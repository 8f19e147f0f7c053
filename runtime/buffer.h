#pragma once
// A Vulkan buffer with its sub-allocated memory. Device buffers are mapped where memory is
// unified (no staging on lavapipe); elsewhere upload/download go through a staging copy.
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <span>
#include <tuple>
#include <vector>

#include "runtime/allocator.h"

namespace vkg {

class Device;

class Buffer {
 public:
  Buffer() = default;
  Buffer(Device& device, VkDeviceSize bytes, MemoryUse use = MemoryUse::Device);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  template <typename T>
  static Buffer of(Device& device, std::span<const T> values, MemoryUse use = MemoryUse::Device) {
    Buffer b(device, values.size_bytes(), use);
    b.upload(values.data(), values.size_bytes());
    return b;
  }

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  // The bytes the Vulkan buffer holds: size() rounded up to whole 16-byte texels, so a vec4
  // texel view can cover a tensor that ends inside the last one; at least 512, and never a
  // power of two. Lavapipe (Mesa 22) compiles a variant of a pipeline for each combination of
  // its texel views' static state, which includes whether the buffer's size is a power of two
  // and a bit it reads from the view's size (see lavapipe_view_bytes in descriptors.cpp):
  // with every buffer alike, one variant serves every tensor.
  VkDeviceSize capacity() const { return capacity(size_); }
  static VkDeviceSize capacity(VkDeviceSize bytes) {
    VkDeviceSize held = std::max<VkDeviceSize>((bytes + 15) / 16 * 16, 512);
    return (held & (held - 1)) == 0 ? held + 16 : held;
  }
  bool valid() const { return buffer_ != VK_NULL_HANDLE; }
  bool mapped() const { return allocation_.mapped != nullptr; }
  void* data() const;  // throws when not mapped

  void upload(const void* src, VkDeviceSize bytes, VkDeviceSize offset = 0);
  void download(void* dst, VkDeviceSize bytes, VkDeviceSize offset = 0) const;
  template <typename T>
  void upload(std::span<const T> values, VkDeviceSize offset = 0) {
    upload(values.data(), values.size_bytes(), offset);
  }
  template <typename T>
  std::vector<T> download() const {
    std::vector<T> out(size_ / sizeof(T));
    download(out.data(), out.size() * sizeof(T));
    return out;
  }

  // A texel view in `format` of `bytes` bytes from `offset` (VK_WHOLE_SIZE: whole texels up
  // to the end), made once per (format, offset, bytes) and kept with the buffer. The offset
  // must meet the device's texel-buffer offset alignment.
  VkBufferView texel_view(VkFormat format, VkDeviceSize offset = 0,
                          VkDeviceSize bytes = VK_WHOLE_SIZE) const;

 private:
  void destroy();

  Device* device_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  Allocation allocation_;
  mutable std::map<std::tuple<VkFormat, VkDeviceSize, VkDeviceSize>, VkBufferView> views_;
};

}  // namespace vkg
