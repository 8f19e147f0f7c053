#include "runtime/recorder.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "runtime/device.h"
#include "runtime/error.h"
#include "runtime/profile.h"
#include "runtime/submit.h"

namespace vkg {
namespace {

constexpr uint32_t kSetsPerPool = 256;
constexpr VkAccessFlags kAllWrites = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
constexpr VkAccessFlags kAllAccess = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                                     VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;

// Every stage a recorded command can run in. A barrier waits on the stages of the accesses
// pending before it and blocks all of these after it: it then orders every later command,
// whatever its kind, after everything before it, which is what lets the recorder forget the
// pending accesses. (Blocking only the next command's stages would leave e.g. a copy after
// two dispatches unordered against the first dispatch's write.)
constexpr VkPipelineStageFlags kTrackedStages =
    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;

VkPipelineStageFlags stage_of(bool transfer) {
  return transfer ? VK_PIPELINE_STAGE_TRANSFER_BIT : VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
}

// The writes the stages in `stages` can make (what a barrier must make available).
VkAccessFlags writes_of(VkPipelineStageFlags stages) {
  VkAccessFlags a = 0;
  if (stages & VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT) a |= VK_ACCESS_SHADER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_TRANSFER_BIT) a |= VK_ACCESS_TRANSFER_WRITE_BIT;
  return a;
}

// Every access the stages in `stages` can make (what a barrier must make visible).
VkAccessFlags accesses_of(VkPipelineStageFlags stages) {
  VkAccessFlags a = 0;
  if (stages & VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT)
    a |= VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
  if (stages & VK_PIPELINE_STAGE_TRANSFER_BIT)
    a |= VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  return a;
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags src_access,
                    VkPipelineStageFlags dst, VkAccessFlags dst_access) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = src_access;
  barrier.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

}  // namespace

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

void Recording::track(Op& op, const std::vector<Access>& accesses) {
  if (encoded_) throw std::logic_error("Recording: cannot add commands after the first submit");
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
    for (const Access& p : pending_) op.src_stages |= stage_of(p.transfer);
    op.dst_stages = kTrackedStages;
    pending_.clear();
    ++barriers_;
  }
  pending_.insert(pending_.end(), accesses.begin(), accesses.end());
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
    if (r.offset + r.size > r.buffer->size())
      throw std::out_of_range(desc.shader + ": binding " + std::to_string(i) +
                              " range overruns its buffer");
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = op.set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    if (kind == Binding::TexelFloat || kind == Binding::TexelFloat4) {
      views[i] = r.buffer->texel_view(kind == Binding::TexelFloat ? VK_FORMAT_R32_SFLOAT
                                                                  : VK_FORMAT_R32G32B32A32_SFLOAT);
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
      writes[i].pTexelBufferView = &views[i];
    } else {
      if (r.buffer->size() > info.max_storage_buffer_range)
        throw std::invalid_argument(desc.shader + ": binding " + std::to_string(i) +
                                    " is a buffer of " + std::to_string(r.buffer->size()) +
                                    " bytes, over the device's storage "
                                    "buffer range of " +
                                    std::to_string(info.max_storage_buffer_range));
      infos[i] = {r.buffer->handle(), 0, VK_WHOLE_SIZE};
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[i].pBufferInfo = &infos[i];
    }
    accesses.push_back(
        {r.buffer->handle(), r.offset, r.offset + r.size, binding_writes(kind), false});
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
  track(op, {{src.handle(), src_offset, src_offset + bytes, false, true},
             {dst.handle(), dst_offset, dst_offset + bytes, true, true}});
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
  track(op, {{dst.handle(), offset, offset + bytes, true, true}});
  ops_.push_back(std::move(op));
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
                 kAllWrites | VK_ACCESS_HOST_WRITE_BIT, kTrackedStages, kAllAccess);
  if (profile_) {
    vkCmdResetQueryPool(cmd_, queries_, 0, static_cast<uint32_t>(ops_.size() + 1));
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
  }
  const Pipeline* bound = nullptr;
  for (uint32_t i = 0; i < ops_.size(); ++i) {
    const Op& op = ops_[i];
    if (op.barrier_before)
      memory_barrier(cmd_, op.src_stages, writes_of(op.src_stages), op.dst_stages,
                     accesses_of(op.dst_stages));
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
