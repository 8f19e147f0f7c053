#pragma once
// An offscreen render target: one render pass with its framebuffer over a colour attachment
// (multisampled or not), an optional single-sampled resolve attachment and a depth
// attachment. Colour and depth are cleared at the start; what the pass leaves is the resolve
// image when there is one, else the colour image (output()). Every attachment is in its
// attachment layout for the whole pass; the recorder transitions images around it.
#include <vulkan/vulkan.h>

#include <array>

#include "runtime/image.h"

namespace vkg {

class Device;

class RenderTarget {
 public:
  // `resolve` is null when `colour` is single-sampled; it must then be single-sampled and
  // the colour's size and format.
  RenderTarget(Device& device, const Image& colour, const Image* resolve, const Image& depth);
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  VkRenderPass render_pass() const { return render_pass_; }
  VkFramebuffer framebuffer() const { return framebuffer_; }
  const Image& colour() const { return colour_; }
  const Image* resolve() const { return resolve_; }
  const Image& depth() const { return depth_; }
  const Image& output() const { return resolve_ ? *resolve_ : colour_; }
  uint32_t width() const { return colour_.width(); }
  uint32_t height() const { return colour_.height(); }
  // The render-area granularity: an area aligned to it renders at full speed.
  VkExtent2D granularity() const { return granularity_; }

 private:
  Device& device_;
  const Image& colour_;
  const Image* resolve_;
  const Image& depth_;
  VkRenderPass render_pass_ = VK_NULL_HANDLE;
  VkFramebuffer framebuffer_ = VK_NULL_HANDLE;
  VkExtent2D granularity_{1, 1};
};

}  // namespace vkg
