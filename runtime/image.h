#pragma once
// A 2D image with its own memory and one view: a colour or depth attachment of an offscreen
// render target. The recorder tracks each image's layout and transitions it where a command
// needs another one; an image's contents are not kept across submits (the first use in a
// recording starts from VK_IMAGE_LAYOUT_UNDEFINED), which suits attachments cleared per frame.
#include <vulkan/vulkan.h>

#include <cstdint>

#include "runtime/allocator.h"

namespace vkg {

class Device;

class Image {
 public:
  // `samples` must be one the device supports for `format` (see max_samples()).
  Image(Device& device, uint32_t width, uint32_t height, VkFormat format,
        VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
  ~Image();
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return image_; }
  VkImageView view() const { return view_; }
  VkFormat format() const { return format_; }
  VkSampleCountFlagBits samples() const { return samples_; }
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  bool is_depth() const;
  VkImageAspectFlags aspect() const;
  uint32_t texel_bytes() const;

 private:
  Device& device_;
  uint32_t width_, height_;
  VkFormat format_;
  VkSampleCountFlagBits samples_;
  VkImage image_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  Allocation allocation_;
};

// The largest sample count <= wanted that colour and depth attachments both support.
VkSampleCountFlagBits supported_samples(const Device& device, uint32_t wanted);

}  // namespace vkg
