#pragma once
// A graphics pipeline for one render target's pass: a vertex and a fragment shader from the
// embedded SPIR-V, storage-buffer bindings (set 0, seen by both stages) that the vertex shader
// pulls its vertices from (no vertex attributes; an index buffer picks gl_VertexIndex),
// specialization constants shared by both stages (no push constants: per-frame values live in a
// buffer the host writes), triangle lists, depth test and write (less), optional back-face culling
// with counter-clockwise front faces, and a dynamic viewport covering the target.
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "runtime/pipeline.h"
#include "runtime/render_pass.h"

namespace vkg {

struct GraphicsPipelineDesc {
  std::string vertex_shader;        // "mesh.vert"
  std::string fragment_shader;      // "mesh.frag"
  std::vector<Binding> bindings;    // binding i of set 0: Read storage buffers
  std::vector<uint32_t> constants;  // specialization constant id i = constants[i]
  bool cull_back_faces = true;
};

class GraphicsPipeline {
 public:
  GraphicsPipeline(Device& device, const RenderTarget& target, GraphicsPipelineDesc desc);
  ~GraphicsPipeline();
  GraphicsPipeline(const GraphicsPipeline&) = delete;
  GraphicsPipeline& operator=(const GraphicsPipeline&) = delete;

  const GraphicsPipelineDesc& desc() const { return desc_; }
  VkPipeline handle() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }

 private:
  Device& device_;
  GraphicsPipelineDesc desc_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace vkg
