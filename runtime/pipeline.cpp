#include "runtime/pipeline.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.h"
#include "runtime/device.h"
#include "runtime/error.h"
#include "runtime/spirv.h"

namespace vkg {
namespace {

VkDescriptorType descriptor_type(Binding b) {
  return b == Binding::TexelFloat || b == Binding::TexelFloat4
             ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
             : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

std::filesystem::path cache_folder() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "vkgesture";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "vkgesture";
  return {};
}

// A cache blob must carry this device's header, or the driver might be handed a foreign one.
bool header_matches(const std::string& blob, const VkPhysicalDeviceProperties& props) {
  if (blob.size() < 16 + VK_UUID_SIZE) return false;
  uint32_t header[4];
  std::memcpy(header, blob.data(), sizeof(header));
  return header[0] >= 16 + VK_UUID_SIZE && header[0] <= blob.size() &&
         header[1] == VK_PIPELINE_CACHE_HEADER_VERSION_ONE && header[2] == props.vendorID &&
         header[3] == props.deviceID &&
         std::memcmp(blob.data() + 16, props.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

const char* binding_name(Binding b) {
  switch (b) {
    case Binding::Read:
      return "Read";
    case Binding::Write:
      return "Write";
    case Binding::ReadWrite:
      return "ReadWrite";
    case Binding::TexelFloat:
      return "TexelFloat";
    case Binding::TexelFloat4:
      return "TexelFloat4";
  }
  return "?";
}

// The recorder trusts the declared access for its barriers, so a binding declared Read that
// the shader writes would silently lose them. Each declared binding must match the
// module: a storage buffer whose readonly/writeonly qualifiers say exactly the declared
// access, or a texel buffer for the texel kinds.
void check_bindings(const PipelineDesc& desc, std::span<const uint32_t> words) {
  std::vector<ShaderBinding> found = reflect_bindings(words);
  auto fail = [&](uint32_t i, const std::string& why) {
    throw std::invalid_argument(desc.shader + ": binding " + std::to_string(i) + " declared " +
                                binding_name(desc.bindings[i]) + " but " + why);
  };
  for (uint32_t i = 0; i < desc.bindings.size(); ++i) {
    auto it = std::find_if(found.begin(), found.end(),
                           [&](const ShaderBinding& b) { return b.binding == i; });
    if (it == found.end()) fail(i, "the shader has no such binding");
    Binding kind = desc.bindings[i];
    if (kind == Binding::TexelFloat || kind == Binding::TexelFloat4) {
      if (!it->texel_buffer) fail(i, "the shader's binding is not a samplerBuffer");
      continue;
    }
    if (!it->storage_buffer) fail(i, "the shader's binding is not a storage buffer");
    bool reads = !it->non_readable, writes = !it->non_writable;
    if (kind == Binding::Read && writes) fail(i, "the shader may write it (not readonly)");
    if (kind == Binding::Write && reads) fail(i, "the shader may read it (not writeonly)");
    if (kind != Binding::Read && !writes) fail(i, "the shader declares it readonly");
    if (kind != Binding::Write && !reads) fail(i, "the shader declares it writeonly");
  }
  for (const ShaderBinding& b : found)
    if (b.binding >= desc.bindings.size())
      throw std::invalid_argument(desc.shader + ": the shader uses binding " +
                                  std::to_string(b.binding) + " but only " +
                                  std::to_string(desc.bindings.size()) + " are declared");
}

}  // namespace

bool binding_writes(Binding b) {
  return b == Binding::Write || b == Binding::ReadWrite;
}

Pipeline::Pipeline(Device& device, VkPipelineCache cache, PipelineDesc desc)
    : device_(device), desc_(std::move(desc)) {
  std::span<const uint32_t> words = find_shader(desc_.shader);
  check_bindings(desc_, words);

  std::vector<VkDescriptorSetLayoutBinding> bindings(desc_.bindings.size());
  for (uint32_t i = 0; i < bindings.size(); ++i) {
    bindings[i].binding = i;
    bindings[i].descriptorType = descriptor_type(desc_.bindings[i]);
    bindings[i].descriptorCount = 1;
    bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = static_cast<uint32_t>(bindings.size());
  set_info.pBindings = bindings.data();
  VKG_VK(vkCreateDescriptorSetLayout, device.handle(), &set_info, nullptr, &set_layout_);

  VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc_.push_bytes};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout_;
  layout_info.pushConstantRangeCount = desc_.push_bytes ? 1 : 0;
  layout_info.pPushConstantRanges = &push;
  VKG_VK(vkCreatePipelineLayout, device.handle(), &layout_info, nullptr, &layout_);

  VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  module_info.codeSize = words.size_bytes();
  module_info.pCode = words.data();
  VkShaderModule module;
  VKG_VK(vkCreateShaderModule, device.handle(), &module_info, nullptr, &module);

  std::vector<VkSpecializationMapEntry> entries(desc_.constants.size());
  for (uint32_t i = 0; i < entries.size(); ++i) entries[i] = {i, i * 4, 4};
  VkSpecializationInfo spec{static_cast<uint32_t>(entries.size()), entries.data(),
                            desc_.constants.size() * 4, desc_.constants.data()};

  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec;
  info.layout = layout_;
  VkResult result = vkCreateComputePipelines(device.handle(), cache, 1, &info, nullptr, &pipeline_);
  vkDestroyShaderModule(device.handle(), module, nullptr);
  if (result != VK_SUCCESS)
    throw std::runtime_error("vkCreateComputePipelines for " + desc_.shader +
                             " failed: " + vk_result_name(result));
}

Pipeline::~Pipeline() {
  if (pipeline_) vkDestroyPipeline(device_.handle(), pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device_.handle(), layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(device_.handle(), set_layout_, nullptr);
}

PipelineCache::PipelineCache(Device& device) : device_(device) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(device.physical(), &props);
  std::string blob;
  std::string path = cache_path();
  if (!path.empty() && std::filesystem::exists(path)) {
    try {
      blob = io::read_file(path);
    } catch (const std::exception&) {
      blob.clear();
    }
    if (!header_matches(blob, props)) blob.clear();  // corrupt or another driver's: start afresh
  }
  VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  info.initialDataSize = blob.size();
  info.pInitialData = blob.empty() ? nullptr : blob.data();
  if (vkCreatePipelineCache(device.handle(), &info, nullptr, &cache_) != VK_SUCCESS) {
    info.initialDataSize = 0;
    info.pInitialData = nullptr;
    VKG_VK(vkCreatePipelineCache, device.handle(), &info, nullptr, &cache_);
  }
}

PipelineCache::~PipelineCache() {
  try {
    save();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: pipeline cache not saved: %s\n", e.what());
  }
  pipelines_.clear();
  if (cache_) vkDestroyPipelineCache(device_.handle(), cache_, nullptr);
}

std::string PipelineCache::cache_path() const {
  auto folder = cache_folder();
  if (folder.empty()) return {};
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(device_.physical(), &props);
  char name[64];
  std::snprintf(name, sizeof(name), "pipelines-%04x-%04x-%08x.bin", props.vendorID, props.deviceID,
                props.driverVersion);
  return (folder / name).string();
}

void PipelineCache::save() const {
  if (pipelines_.empty()) return;
  std::string path = cache_path();
  if (path.empty()) return;
  size_t size = 0;
  VKG_VK(vkGetPipelineCacheData, device_.handle(), cache_, &size, nullptr);
  std::string blob(size, '\0');
  VKG_VK(vkGetPipelineCacheData, device_.handle(), cache_, &size, blob.data());
  blob.resize(size);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  io::write_file_atomic(path, std::as_bytes(std::span(blob)));
}

std::set<std::string> PipelineCache::shaders() const {
  std::set<std::string> names;
  for (const auto& [desc, pipeline] : pipelines_) names.insert(desc.shader);
  return names;
}

const Pipeline& PipelineCache::get(const PipelineDesc& desc) {
  auto it = pipelines_.find(desc);
  if (it == pipelines_.end())
    it = pipelines_.emplace(desc, std::make_unique<Pipeline>(device_, cache_, desc)).first;
  return *it->second;
}

}  // namespace vkg
