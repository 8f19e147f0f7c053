#pragma once
// Compute pipelines keyed by (shader, binding layout, specialization constants, push size),
// built once per key and kept for the device's lifetime. The VkPipelineCache behind them
// persists under $XDG_CACHE_HOME/vkgesture (or ~/.cache/vkgesture).
#include <vulkan/vulkan.h>

#include <compare>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace vkg {

class Device;

// What a shader's binding i (set 0) is, and how the shader accesses it. The recorder
// derives barriers from the access.
enum class Binding : uint8_t {
  Read,         // readonly SSBO
  Write,        // writeonly SSBO
  ReadWrite,    // SSBO
  TexelFloat,   // uniform texel buffer, R32_SFLOAT view (samplerBuffer, one float a texel)
  TexelFloat4,  // uniform texel buffer, R32G32B32A32_SFLOAT view (4 floats a texel)
};

bool binding_writes(Binding b);

struct PipelineDesc {
  std::string shader;               // embedded shader name, "gemm.comp"
  std::vector<Binding> bindings;    // binding i of descriptor set 0
  std::vector<uint32_t> constants;  // specialization constant id i = constants[i]
  uint32_t push_bytes = 0;

  auto operator<=>(const PipelineDesc&) const = default;
};

// Bit pattern of a float specialization constant.
inline uint32_t spec_float(float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  return bits;
}

class Pipeline {
 public:
  Pipeline(Device& device, VkPipelineCache cache, PipelineDesc desc);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  const PipelineDesc& desc() const { return desc_; }
  VkPipeline handle() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }

 private:
  Device& device_;
  PipelineDesc desc_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

class PipelineCache {
 public:
  explicit PipelineCache(Device& device);
  ~PipelineCache();  // writes the cache file back
  PipelineCache(const PipelineCache&) = delete;
  PipelineCache& operator=(const PipelineCache&) = delete;

  const Pipeline& get(const PipelineDesc& desc);
  // The driver's cache object, shared with graphics pipelines (runtime/graphics_pipeline.h).
  VkPipelineCache handle() const { return cache_; }
  size_t size() const { return pipelines_.size(); }
  // Names of the shaders that have at least one pipeline.
  std::set<std::string> shaders() const;
  void save() const;

 private:
  std::string cache_path() const;

  Device& device_;
  VkPipelineCache cache_ = VK_NULL_HANDLE;
  std::map<PipelineDesc, std::unique_ptr<Pipeline>> pipelines_;
};

}  // namespace vkg
