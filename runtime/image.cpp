#include "runtime/image.h"

#include <stdexcept>
#include <string>

#include "runtime/device.h"
#include "runtime/error.h"

namespace vkg {

Image::Image(Device& device, uint32_t width, uint32_t height, VkFormat format,
             VkSampleCountFlagBits samples)
    : device_(device), width_(width), height_(height), format_(format), samples_(samples) {
  if (width == 0 || height == 0) throw std::invalid_argument("Image: empty size");
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = samples;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = is_depth() ? VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT
                          : VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  // Only single-sampled images can be copied out.
  if (samples == VK_SAMPLE_COUNT_1_BIT) info.usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VKG_VK(vkCreateImage, device.handle(), &info, nullptr, &image_);
  try {
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device.handle(), image_, &req);
    allocation_ = device.allocator().allocate(req, MemoryUse::Device);
    VKG_VK(vkBindImageMemory, device.handle(), image_, allocation_.memory, allocation_.offset);
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = image_;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {aspect(), 0, 1, 0, 1};
    VKG_VK(vkCreateImageView, device.handle(), &view, nullptr, &view_);
  } catch (...) {
    if (allocation_.memory) device.allocator().release(allocation_);
    vkDestroyImage(device.handle(), image_, nullptr);
    throw;
  }
}

Image::~Image() {
  if (view_) vkDestroyImageView(device_.handle(), view_, nullptr);
  if (image_) vkDestroyImage(device_.handle(), image_, nullptr);
  if (allocation_.memory) device_.allocator().release(allocation_);
}

bool Image::is_depth() const {
  return format_ == VK_FORMAT_D32_SFLOAT || format_ == VK_FORMAT_D16_UNORM ||
         format_ == VK_FORMAT_D24_UNORM_S8_UINT || format_ == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

VkImageAspectFlags Image::aspect() const {
  return is_depth() ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

uint32_t Image::texel_bytes() const {
  switch (format_) {
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_R32_SFLOAT:
      return 4;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
      return 16;
    default:
      throw std::invalid_argument("Image: no texel size known for format " +
                                  std::to_string(int(format_)));
  }
}

VkSampleCountFlagBits supported_samples(const Device& device, uint32_t wanted) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(device.physical(), &props);
  VkSampleCountFlags both =
      props.limits.framebufferColorSampleCounts & props.limits.framebufferDepthSampleCounts;
  for (uint32_t s = 64; s > 1; s /= 2)
    if (s <= wanted && (both & s)) return VkSampleCountFlagBits(s);
  return VK_SAMPLE_COUNT_1_BIT;
}

}  // namespace vkg
