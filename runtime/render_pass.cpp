#include "runtime/render_pass.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "runtime/device.h"
#include "runtime/error.h"

namespace vkg {

RenderTarget::RenderTarget(Device& device, const Image& colour, const Image* resolve,
                           const Image& depth)
    : device_(device), colour_(colour), resolve_(resolve), depth_(depth) {
  bool multisampled = colour.samples() != VK_SAMPLE_COUNT_1_BIT;
  if (multisampled != (resolve != nullptr))
    throw std::invalid_argument("RenderTarget: a multisampled colour needs a resolve image");
  if (resolve &&
      (resolve->samples() != VK_SAMPLE_COUNT_1_BIT || resolve->format() != colour.format() ||
       resolve->width() != colour.width() || resolve->height() != colour.height()))
    throw std::invalid_argument("RenderTarget: resolve image must match the colour, one sample");
  if (!depth.is_depth() || depth.samples() != colour.samples() || depth.width() != colour.width() ||
      depth.height() != colour.height())
    throw std::invalid_argument("RenderTarget: depth must match the colour's size and samples");

  constexpr VkImageLayout kColour = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  constexpr VkImageLayout kDepth = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  std::vector<VkAttachmentDescription> attachments;
  VkAttachmentDescription c{};
  c.format = colour.format();
  c.samples = colour.samples();
  c.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  c.storeOp = multisampled ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
  c.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  c.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  c.initialLayout = kColour;
  c.finalLayout = kColour;
  attachments.push_back(c);
  VkAttachmentDescription d = c;
  d.format = depth.format();
  d.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  d.initialLayout = kDepth;
  d.finalLayout = kDepth;
  attachments.push_back(d);
  if (resolve) {
    VkAttachmentDescription r = c;
    r.samples = VK_SAMPLE_COUNT_1_BIT;
    r.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    r.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachments.push_back(r);
  }
  VkAttachmentReference colour_ref{0, kColour}, depth_ref{1, kDepth}, resolve_ref{2, kColour};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &colour_ref;
  subpass.pResolveAttachments = resolve ? &resolve_ref : nullptr;
  subpass.pDepthStencilAttachment = &depth_ref;
  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = uint32_t(attachments.size());
  info.pAttachments = attachments.data();
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  VKG_VK(vkCreateRenderPass, device.handle(), &info, nullptr, &render_pass_);
  vkGetRenderAreaGranularity(device.handle(), render_pass_, &granularity_);
  granularity_.width = std::max(granularity_.width, 1u);
  granularity_.height = std::max(granularity_.height, 1u);

  std::vector<VkImageView> views = {colour.view(), depth.view()};
  if (resolve) views.push_back(resolve->view());
  VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fb.renderPass = render_pass_;
  fb.attachmentCount = uint32_t(views.size());
  fb.pAttachments = views.data();
  fb.width = colour.width();
  fb.height = colour.height();
  fb.layers = 1;
  VkResult result = vkCreateFramebuffer(device.handle(), &fb, nullptr, &framebuffer_);
  if (result != VK_SUCCESS) {
    vkDestroyRenderPass(device.handle(), render_pass_, nullptr);
    vk_check(result, "vkCreateFramebuffer");
  }
}

RenderTarget::~RenderTarget() {
  if (framebuffer_) vkDestroyFramebuffer(device_.handle(), framebuffer_, nullptr);
  if (render_pass_) vkDestroyRenderPass(device_.handle(), render_pass_, nullptr);
}

}  // namespace vkg
