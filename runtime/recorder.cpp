#include "runtime/recorder.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "runtime/device.h"
#include "runtime/error.h"
#include "runtime/fault.h"
#include "runtime/profile.h"
#include "runtime/submit.h"

namespace vkg {
namespace {

constexpr uint32_t kSetsPerPool = 256;

// Whether `r` is non-empty and lies within `bounds`.
bool inside(const VkRect2D& r, const VkRect2D& bounds) {
  return r.extent.width > 0 && r.extent.height > 0 && r.offset.x >= bounds.offset.x &&
         r.offset.y >= bounds.offset.y &&
         int64_t(r.offset.x) + r.extent.width <= int64_t(bounds.offset.x) + bounds.extent.width &&
         int64_t(r.offset.y) + r.extent.height <= int64_t(bounds.offset.y) + bounds.extent.height;
}
constexpr VkPipelineStageFlags kShaderStages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                                               VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
                                               VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;
constexpr VkPipelineStageFlags kDepthStages =
    VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
// What a render pass touches: the index buffer, the shaders that pull vertices, and the
// attachments.
constexpr VkPipelineStageFlags kGraphicsStages =
    VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT |
    VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | kDepthStages |
    VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
constexpr VkAccessFlags kAllWrites = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT |
                                     VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                                     VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;

// Every stage a recorded command can run in. A barrier waits on the stages of the accesses
// pending before it and blocks all of these after it: it then orders every later command,
// whatever its kind, after everything before it, which is what lets the recorder forget the
// pending accesses. (Blocking only the next command's stages would leave e.g. a copy after
// two dispatches unordered against the first dispatch's write.)
constexpr VkPipelineStageFlags kTrackedStages =
    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT | kGraphicsStages;

template <typename Stage>
VkPipelineStageFlags stage_of(Stage stage) {
  switch (stage) {
    case Stage::Compute:
      return VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    case Stage::Transfer:
      return VK_PIPELINE_STAGE_TRANSFER_BIT;
    case Stage::Graphics:
      return kGraphicsStages;
  }
  return VK_PIPELINE_STAGE_ALL_COMMANDS_BIT;
}

// The writes the stages in `stages` can make (what a barrier must make available).
VkAccessFlags writes_of(VkPipelineStageFlags stages) {
  VkAccessFlags a = 0;
  if (stages & kShaderStages) a |= VK_ACCESS_SHADER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_TRANSFER_BIT) a |= VK_ACCESS_TRANSFER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT)
    a |= VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  if (stages & kDepthStages) a |= VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  return a;
}

// Every access the stages in `stages` can make (what a barrier must make visible).
VkAccessFlags accesses_of(VkPipelineStageFlags stages) {
  VkAccessFlags a = 0;
  if (stages & kShaderStages) a |= VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_TRANSFER_BIT)
    a |= VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_VERTEX_INPUT_BIT) a |= VK_ACCESS_INDEX_READ_BIT;
  if (stages & VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT)
    a |= VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  if (stages & kDepthStages)
    a |= VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  return a;
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags src_access,
                    VkPipelineStageFlags dst, VkAccessFlags dst_access) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = src_access;
  barrier.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

// The barrier before a command: every write of `src` made visible to `dst`, and the image
// layout transitions in `images` (their access masks are derived from the same stages).
// With no earlier command to wait for (src 0), it waits on the previous submit's commands.
void command_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                     std::vector<VkImageMemoryBarrier> images) {
  if (src == 0) src = VK_PIPELINE_STAGE_ALL_COMMANDS_BIT;
  VkAccessFlags src_access = src == VK_PIPELINE_STAGE_ALL_COMMANDS_BIT ? 0 : writes_of(src);
  VkMemoryBarrier memory{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  memory.srcAccessMask = src_access;
  memory.dstAccessMask = accesses_of(dst);
  for (VkImageMemoryBarrier& b : images) {
    b.srcAccessMask = src_access;
    b.dstAccessMask = accesses_of(dst);
  }
  vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &memory, 0, nullptr, uint32_t(images.size()),
                       images.data());
}

bool texel_binding(Binding kind) {
  return kind == Binding::TexelFloat || kind == Binding::TexelFloat4;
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
  VkDeviceSize whole = (range.buffer->size() - begin) / texel;  // whole texels to the end
  return {begin, begin + std::min(texels, std::max<VkDeviceSize>(whole, 1)) * texel};
}

uint32_t binding_element_offset(const DeviceInfo& info, Binding kind, const BufferRange& range) {
  return static_cast<uint32_t>((range.offset - binding_extent(info, kind, range).begin) / 4);
}

Recording::Recording(Device& device, bool profile)
    : device_(device),
      profile_((profile || Profile::global().enabled()) && device.info().timestamps) {}

Recording::~Recording() {
  VkDevice d = device_.handle();
  if (submitted_ != completed_ &&
      vkWaitForFences(d, 1, &fence_, VK_TRUE, uint64_t(gpu_timeout().count())) != VK_SUCCESS) {
    for (std::unique_ptr<Buffer>& buffer : scratch_) buffer.release();  // still in use
    return;
  }
  if (fence_) vkDestroyFence(d, fence_, nullptr);
  if (queries_) vkDestroyQueryPool(d, queries_, nullptr);
  if (cmd_) vkFreeCommandBuffers(d, device_.command_pool(), 1, &cmd_);
  for (VkDescriptorPool pool : pools_) vkDestroyDescriptorPool(d, pool, nullptr);
}

VkDescriptorSet Recording::allocate_set(VkDescriptorSetLayout layout) {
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
                                  {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kSetsPerPool * 4}};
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

void Recording::track(Op& op, const std::vector<Access>& accesses,
                      const std::vector<ImageUse>& images) {
  if (encoded_) throw std::logic_error("Recording: cannot add commands after the first submit");
  // An image needs a barrier when its layout changes, or on a write-involving reuse.
  for (const ImageUse& u : images) {
    VkImage h = u.image->handle();
    VkImageLayout current = layouts_.try_emplace(h, VK_IMAGE_LAYOUT_UNDEFINED).first->second;
    if (current != u.layout) op.barrier_before = true;
    for (const ImageAccess& p : pending_images_)
      if (p.image == h && (p.write || u.write)) op.barrier_before = true;
  }
  for (const Access& a : accesses) {
    for (const Access& p : pending_) {
      bool overlap = a.buffer == p.buffer && a.begin < p.end && p.begin < a.end;
      if (overlap && (a.write || p.write)) {
        op.barrier_before = true;
        break;
      }
    }
    if (op.barrier_before) break;
  }
  if (op.barrier_before) {
    for (const Access& p : pending_) op.src_stages |= stage_of(p.stage);
    for (const ImageAccess& p : pending_images_) op.src_stages |= stage_of(p.stage);
    op.dst_stages = kTrackedStages;
    pending_.clear();
    pending_images_.clear();
    ++barriers_;
  }
  pending_.insert(pending_.end(), accesses.begin(), accesses.end());
  for (const ImageUse& u : images) {
    pending_images_.push_back({u.image->handle(), u.write, u.stage});
    VkImageLayout& layout = layouts_[u.image->handle()];
    if (layout == u.layout) continue;
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.oldLayout = layout;
    b.newLayout = u.layout;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = u.image->handle();
    b.subresourceRange = {u.image->aspect(), 0, 1, 0, 1};
    op.image_barriers.push_back(b);
    layout = u.layout;
  }
}

void Recording::dispatch(const Pipeline& pipeline, std::span<const BufferRange> buffers,
                         Groups groups, const void* push, uint32_t push_bytes, std::string label) {
  const PipelineDesc& desc = pipeline.desc();
  if (buffers.size() != desc.bindings.size())
    throw std::invalid_argument(desc.shader + ": " + std::to_string(buffers.size()) +
                                " buffers given for " + std::to_string(desc.bindings.size()) +
                                " bindings");
  if (push_bytes != desc.push_bytes)
    throw std::invalid_argument(desc.shader + ": push constants of " + std::to_string(push_bytes) +
                                " bytes, pipeline expects " + std::to_string(desc.push_bytes));
  const DeviceInfo& info = device_.info();
  if (groups.x == 0 || groups.y == 0 || groups.z == 0) return;  // nothing to do

  Op op{Kind::Dispatch};
  op.pipeline = &pipeline;
  op.groups = groups;
  op.label = std::move(label);
  if (op.label.empty()) op.label = desc.shader;
  op.push_bytes = push_bytes;
  if (push_bytes) std::memcpy(op.push.data(), push, push_bytes);
  op.set = allocate_set(pipeline.set_layout());

  std::vector<Access> accesses;
  std::vector<VkDescriptorBufferInfo> infos(buffers.size());
  std::vector<VkBufferView> views(buffers.size());
  std::vector<VkWriteDescriptorSet> writes(buffers.size());
  for (uint32_t i = 0; i < buffers.size(); ++i) {
    const BufferRange& r = buffers[i];
    Binding kind = desc.bindings[i];
    if (!r.buffer->valid())
      throw std::invalid_argument(desc.shader + ": binding " + std::to_string(i) +
                                  " is an empty buffer");
    if (r.offset % 4 || r.offset + r.size > r.buffer->size())
      throw std::out_of_range(desc.shader + ": binding " + std::to_string(i) +
                              " range overruns its buffer or is not 4-byte aligned");
    BindingExtent extent = binding_extent(info, kind, r);
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = op.set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    if (texel_binding(kind)) {
      views[i] = r.buffer->texel_view(
          kind == Binding::TexelFloat ? VK_FORMAT_R32_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT,
          extent.begin, extent.end - extent.begin);
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
      writes[i].pTexelBufferView = &views[i];
    } else {
      if (extent.end - extent.begin > info.max_storage_buffer_range)
        throw std::invalid_argument(desc.shader + ": binding " + std::to_string(i) + " spans " +
                                    std::to_string(extent.end - extent.begin) +
                                    " bytes, over the device's storage buffer range of " +
                                    std::to_string(info.max_storage_buffer_range));
      infos[i] = {r.buffer->handle(), extent.begin, extent.end - extent.begin};
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[i].pBufferInfo = &infos[i];
    }
    accesses.push_back(
        {r.buffer->handle(), extent.begin, extent.end, binding_writes(kind), Stage::Compute});
  }
  vkUpdateDescriptorSets(device_.handle(), static_cast<uint32_t>(writes.size()), writes.data(), 0,
                         nullptr);
  track(op, accesses);
  ops_.push_back(std::move(op));
  ++dispatches_;
}

const Buffer& Recording::scratch(VkDeviceSize bytes) {
  scratch_.push_back(std::make_unique<Buffer>(device_, bytes));
  return *scratch_.back();
}

BufferRange Recording::unused_binding(Binding kind) {
  if (binding_writes(kind)) return scratch(16);
  if (!unused_read_) unused_read_ = &scratch(16);
  return *unused_read_;
}

std::span<std::byte> Recording::upload(const Buffer& dst, VkDeviceSize offset, VkDeviceSize bytes) {
  if (offset > dst.size()) throw std::out_of_range("Recording::upload: offset past the buffer");
  if (bytes == VK_WHOLE_SIZE) bytes = dst.size() - offset;
  scratch_.push_back(std::make_unique<Buffer>(device_, bytes, MemoryUse::Host));
  const Buffer& staging = *scratch_.back();
  copy(staging, dst, bytes, 0, offset);
  return {static_cast<std::byte*>(staging.data()), bytes};
}

const Buffer& Recording::download(const Buffer& src, VkDeviceSize offset, VkDeviceSize bytes) {
  if (offset > src.size()) throw std::out_of_range("Recording::download: offset past the buffer");
  if (bytes == VK_WHOLE_SIZE) bytes = src.size() - offset;
  scratch_.push_back(std::make_unique<Buffer>(device_, bytes, MemoryUse::Host));
  const Buffer& staging = *scratch_.back();
  copy(src, staging, bytes, offset, 0);
  return staging;
}

void Recording::copy(const Buffer& src, const Buffer& dst, VkDeviceSize bytes,
                     VkDeviceSize src_offset, VkDeviceSize dst_offset) {
  if (src_offset + bytes > src.size() || dst_offset + bytes > dst.size())
    throw std::out_of_range("Recording::copy: range overruns a buffer");
  if (bytes == 0) return;
  Op op{Kind::Copy};
  op.label = "copy";
  op.src = src.handle();
  op.dst = dst.handle();
  op.src_offset = src_offset;
  op.dst_offset = dst_offset;
  op.bytes = bytes;
  track(op, {{src.handle(), src_offset, src_offset + bytes, false, Stage::Transfer},
             {dst.handle(), dst_offset, dst_offset + bytes, true, Stage::Transfer}});
  ops_.push_back(std::move(op));
}

void Recording::fill(const Buffer& dst, uint32_t word, VkDeviceSize offset, VkDeviceSize bytes) {
  if (bytes == VK_WHOLE_SIZE) bytes = dst.size() - offset;
  if (offset % 4 || bytes % 4 || offset + bytes > dst.size())
    throw std::invalid_argument(
        "Recording::fill: range must be 4-byte aligned and inside the buffer");
  if (bytes == 0) return;
  Op op{Kind::Fill};
  op.label = "fill";
  op.dst = dst.handle();
  op.dst_offset = offset;
  op.bytes = bytes;
  op.word = word;
  track(op, {{dst.handle(), offset, offset + bytes, true, Stage::Transfer}});
  ops_.push_back(std::move(op));
}

void Recording::draw(const RenderTarget& target, const GraphicsPipeline& pipeline,
                     std::span<const BufferRange> buffers, const Buffer& indices,
                     std::array<float, 4> clear_colour, std::string label,
                     std::optional<VkRect2D> area) {
  const GraphicsPipelineDesc& desc = pipeline.desc();
  VkRect2D whole{{0, 0}, {target.width(), target.height()}};
  if (area && !inside(*area, whole))
    throw std::invalid_argument(desc.vertex_shader +
                                ": the render area is empty or leaves the target");
  if (buffers.size() != desc.bindings.size())
    throw std::invalid_argument(desc.vertex_shader + ": " + std::to_string(buffers.size()) +
                                " buffers given for " + std::to_string(desc.bindings.size()) +
                                " bindings");
  Op op{Kind::Draw};
  op.graphics = &pipeline;
  op.target = &target;
  if (!indices.valid() || indices.size() % 12)
    throw std::invalid_argument(desc.vertex_shader +
                                ": the index buffer must hold whole triangles");
  op.indices = indices.handle();
  op.index_count = uint32_t(indices.size() / 4);
  op.clear = clear_colour;
  op.area = area.value_or(whole);
  op.label = label.empty() ? desc.vertex_shader : std::move(label);
  op.set = allocate_set(pipeline.set_layout());
  std::vector<Access> accesses;
  std::vector<VkDescriptorBufferInfo> infos(buffers.size());
  std::vector<VkWriteDescriptorSet> writes(buffers.size());
  for (uint32_t i = 0; i < buffers.size(); ++i) {
    const BufferRange& r = buffers[i];
    if (!r.buffer->valid() || r.offset + r.size > r.buffer->size() ||
        r.buffer->size() > device_.info().max_storage_buffer_range)
      throw std::invalid_argument(desc.vertex_shader + ": binding " + std::to_string(i) +
                                  " is empty, overrun or past the storage-buffer range");
    infos[i] = {r.buffer->handle(), 0, VK_WHOLE_SIZE};
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = op.set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
    accesses.push_back({r.buffer->handle(), r.offset, r.offset + r.size, false, Stage::Graphics});
  }
  vkUpdateDescriptorSets(device_.handle(), uint32_t(writes.size()), writes.data(), 0, nullptr);
  accesses.push_back({indices.handle(), 0, indices.size(), false, Stage::Graphics});
  std::vector<ImageUse> images = {
      {&target.colour(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, true, Stage::Graphics},
      {&target.depth(), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, true, Stage::Graphics}};
  if (target.resolve())
    images.push_back(
        {target.resolve(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, true, Stage::Graphics});
  track(op, accesses, images);
  ops_.push_back(std::move(op));
}

void Recording::copy(const Image& src, const Buffer& dst, VkDeviceSize dst_offset) {
  copy(src, {{0, 0}, {src.width(), src.height()}}, dst, dst_offset);
}

void Recording::copy(const Image& src, VkRect2D region, const Buffer& dst,
                     VkDeviceSize dst_offset) {
  if (src.samples() != VK_SAMPLE_COUNT_1_BIT || src.is_depth())
    throw std::invalid_argument("Recording::copy: only single-sampled colour images copy out");
  if (!inside(region, {{0, 0}, {src.width(), src.height()}}))
    throw std::invalid_argument("Recording::copy: the region is empty or leaves the image");
  VkDeviceSize bytes = VkDeviceSize(src.width()) * src.height() * src.texel_bytes();
  if (dst_offset + bytes > dst.size())
    throw std::out_of_range("Recording::copy: the image overruns the buffer");
  // The bytes written: from the region's first texel to its last.
  VkDeviceSize row = VkDeviceSize(src.width()) * src.texel_bytes();
  VkDeviceSize first = dst_offset + VkDeviceSize(region.offset.y) * row +
                       VkDeviceSize(region.offset.x) * src.texel_bytes();
  VkDeviceSize last = first + VkDeviceSize(region.extent.height - 1) * row +
                      VkDeviceSize(region.extent.width) * src.texel_bytes();
  Op op{Kind::CopyImage};
  op.label = "copy image";
  op.src_image = &src;
  op.area = region;
  op.dst = dst.handle();
  op.dst_offset = dst_offset;
  op.bytes = bytes;
  track(op, {{dst.handle(), first, last, true, Stage::Transfer}},
        {{&src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, false, Stage::Transfer}});
  ops_.push_back(std::move(op));
}

void Recording::encode_draw(const Op& op) {
  const RenderTarget& target = *op.target;
  VkClearValue clears[3]{};
  std::memcpy(clears[0].color.float32, op.clear.data(), sizeof(float) * 4);
  clears[1].depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = target.render_pass();
  begin.framebuffer = target.framebuffer();
  begin.renderArea = op.area;
  begin.clearValueCount = target.resolve() ? 3 : 2;
  begin.pClearValues = clears;
  vkCmdBeginRenderPass(cmd_, &begin, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, op.graphics->handle());
  vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, op.graphics->layout(), 0, 1,
                          &op.set, 0, nullptr);
  VkViewport viewport{0, 0, float(target.width()), float(target.height()), 0, 1};
  vkCmdSetViewport(cmd_, 0, 1, &viewport);
  vkCmdSetScissor(cmd_, 0, 1, &op.area);
  vkCmdBindIndexBuffer(cmd_, op.indices, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd_, op.index_count, 1, 0, 0, 0);
  vkCmdEndRenderPass(cmd_);
}

void Recording::encode() {
  VkDevice d = device_.handle();
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = device_.command_pool();
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VKG_VK(vkAllocateCommandBuffers, d, &alloc, &cmd_);
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VKG_VK(vkCreateFence, d, &fence_info, nullptr, &fence_);
  if (profile_) {
    VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    q.queryType = VK_QUERY_TYPE_TIMESTAMP;
    q.queryCount = static_cast<uint32_t>(ops_.size() + 1);
    VKG_VK(vkCreateQueryPool, d, &q, nullptr, &queries_);
  }

  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  VKG_VK(vkBeginCommandBuffer, cmd_, &begin);
  // Work from earlier submits and host writes become visible to this one.
  memory_barrier(cmd_, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                 kAllWrites | VK_ACCESS_HOST_WRITE_BIT, kTrackedStages,
                 accesses_of(kTrackedStages));
  if (profile_) {
    vkCmdResetQueryPool(cmd_, queries_, 0, static_cast<uint32_t>(ops_.size() + 1));
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
  }
  const Pipeline* bound = nullptr;
  for (uint32_t i = 0; i < ops_.size(); ++i) {
    const Op& op = ops_[i];
    if (op.barrier_before) command_barrier(cmd_, op.src_stages, op.dst_stages, op.image_barriers);
    switch (op.kind) {
      case Kind::Dispatch:
        if (bound != op.pipeline) {
          vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, op.pipeline->handle());
          bound = op.pipeline;
        }
        vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, op.pipeline->layout(), 0, 1,
                                &op.set, 0, nullptr);
        if (op.push_bytes)
          vkCmdPushConstants(cmd_, op.pipeline->layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0,
                             op.push_bytes, op.push.data());
        vkCmdDispatch(cmd_, op.groups.x, op.groups.y, op.groups.z);
        break;
      case Kind::Copy: {
        VkBufferCopy region{op.src_offset, op.dst_offset, op.bytes};
        vkCmdCopyBuffer(cmd_, op.src, op.dst, 1, &region);
        break;
      }
      case Kind::Fill:
        vkCmdFillBuffer(cmd_, op.dst, op.dst_offset, op.bytes, op.word);
        break;
      case Kind::Draw:
        encode_draw(op);
        break;
      case Kind::CopyImage: {
        const VkRect2D& a = op.area;
        VkBufferImageCopy region{};
        region.bufferOffset = op.dst_offset + (VkDeviceSize(a.offset.y) * op.src_image->width() +
                                               VkDeviceSize(a.offset.x)) *
                                                  op.src_image->texel_bytes();
        region.bufferRowLength = op.src_image->width();
        region.imageSubresource = {op.src_image->aspect(), 0, 0, 1};
        region.imageOffset = {a.offset.x, a.offset.y, 0};
        region.imageExtent = {a.extent.width, a.extent.height, 1};
        vkCmdCopyImageToBuffer(cmd_, op.src_image->handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               op.dst, 1, &region);
        break;
      }
    }
    if (profile_) vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, i + 1);
  }
  memory_barrier(cmd_, kTrackedStages, kAllWrites, VK_PIPELINE_STAGE_HOST_BIT,
                 VK_ACCESS_HOST_READ_BIT);
  VKG_VK(vkEndCommandBuffer, cmd_);
  encoded_ = true;
}

Ticket Recording::start() {
  if (submitted_ != completed_ && !finished(submitted_))
    throw std::runtime_error(
        "Recording::start: the previous submission has not finished (wait for its ticket; "
        "after a reported hang the recording cannot be replayed)");
  if (!encoded_) encode();
  VKG_VK(vkResetFences, device_.handle(), 1, &fence_);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  vk_check(injected_fault(Fault::Submit), "vkQueueSubmit");
  VKG_VK(vkQueueSubmit, device_.queue(), 1, &submit, fence_);
  return Ticket(*this, ++submitted_);
}

bool Recording::finished(uint64_t serial) {
  if (serial <= completed_) return true;
  VkResult result = vkGetFenceStatus(device_.handle(), fence_);
  if (result == VK_NOT_READY) return false;
  vk_check(result, "vkGetFenceStatus");
  mark_completed();
  return true;
}

void Recording::mark_completed() {
  completed_ = submitted_;
  if (profile_ && Profile::global().enabled())
    for (const Timing& t : timings()) Profile::global().add(t.label, t.milliseconds);
}

void Recording::wait(uint64_t serial) {
  if (serial <= completed_) return;
  auto timeout = gpu_timeout();
  VkResult result =
      vkWaitForFences(device_.handle(), 1, &fence_, VK_TRUE, uint64_t(timeout.count()));
  if (result == VK_TIMEOUT) {
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%g", double(timeout.count()) * 1e-9);
    throw std::runtime_error("the GPU did not finish a recording of " +
                             std::to_string(ops_.size()) + " commands within " + seconds +
                             " s (hang? raise VKG_GPU_TIMEOUT for very long work)");
  }
  vk_check(result, "vkWaitForFences");
  mark_completed();
}

void Ticket::wait() const {
  recording_->wait(serial_);
}

bool Ticket::done() const {
  return recording_->finished(serial_);
}

std::vector<Recording::Timing> Recording::timings() const {
  std::vector<Timing> out;
  if (!profile_ || !encoded_) return out;
  std::vector<uint64_t> stamps(ops_.size() + 1);
  VkResult result = vkGetQueryPoolResults(
      device_.handle(), queries_, 0, static_cast<uint32_t>(stamps.size()),
      stamps.size() * sizeof(uint64_t), stamps.data(), sizeof(uint64_t), VK_QUERY_RESULT_64_BIT);
  if (result != VK_SUCCESS) return out;
  double period_ms = device_.info().timestamp_period_ns * 1e-6;
  for (size_t i = 0; i < ops_.size(); ++i)
    out.push_back({ops_[i].label, static_cast<double>(stamps[i + 1] - stamps[i]) * period_ms});
  return out;
}

}  // namespace vkg
