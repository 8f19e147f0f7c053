#pragma once
// How a recorded command's buffers reach its shaders: the byte ranges it names, the bytes
// each binding kind exposes of them, and the descriptor sets (with texel views) that bind
// them, shared by dispatches and draws.
#include <vulkan/vulkan.h>

#include <span>
#include <string>
#include <vector>

#include "runtime/buffer.h"
#include "runtime/hazards.h"
#include "runtime/pipeline.h"

namespace vkg {

class Device;
struct DeviceInfo;

// The bytes of a buffer that one binding (or a copy/fill) touches. A dispatch binds each
// range on its own (descriptor offset and range, or a texel view of just those bytes), from
// the offset rounded down to the device's descriptor alignment: see binding_extent. So a
// kernel cannot reach bytes it did not declare, and synchronization validation judges each
// tensor of a shared buffer (an activation arena, the flat parameters) by its own bytes.
struct BufferRange {
  BufferRange(const Buffer& b)
      : buffer(&b), offset(0), size(b.size()) {}  // NOLINT: implicit by design
  BufferRange(const Buffer& b, VkDeviceSize off, VkDeviceSize bytes)
      : buffer(&b), offset(off), size(bytes) {}
  const Buffer* buffer;
  VkDeviceSize offset;
  VkDeviceSize size;
};

// The bytes a binding of `kind` exposes for `range`: from the range's offset rounded down to
// the device's storage- or texel-buffer offset alignment (16 bytes at least for texel
// bindings, so a 4-float view keeps the elements' 4-alignment) to the range's end, in whole
// texels for texel bindings (the last texel never past the buffer). Shaders index the
// binding from `begin`; the recorder orders commands by these bytes.
struct BindingExtent {
  VkDeviceSize begin, end;
};
BindingExtent binding_extent(const DeviceInfo& info, Binding kind, const BufferRange& range);
// Where `range` starts inside its binding, in floats: the element offset a shader adds.
uint32_t binding_element_offset(const DeviceInfo& info, Binding kind, const BufferRange& range);

// What a binding's descriptor covers. Compute kernels get their ranges' extents; the render
// shaders index whole buffers (at gl_VertexIndex), so a draw binds each buffer whole and is
// ordered by the ranges it names.
enum class BindingScope : uint8_t { Extent, WholeBuffer };

// Throws std::invalid_argument unless there is one buffer for each binding.
void require_binding_count(const std::string& shader, std::span<const Binding> kinds,
                           std::span<const BufferRange> buffers);

// A descriptor set with its bindings written, and the buffer bytes they let the command touch.
struct BoundSet {
  VkDescriptorSet set;
  std::vector<BufferAccess> accesses;
};

// The descriptor sets of one recording, from pools that grow as it needs and are destroyed
// with it.
class DescriptorSets {
 public:
  explicit DescriptorSets(Device& device) : device_(device) {}
  ~DescriptorSets();
  DescriptorSets(const DescriptorSets&) = delete;
  DescriptorSets& operator=(const DescriptorSets&) = delete;

  // A set of `layout` whose binding i is buffers[i] as kinds[i] declares it (a storage
  // buffer or a texel view), for a command of `stage`. The counts must match: callers check
  // with require_binding_count first, before anything else they report. `shader` names the
  // command in errors.
  BoundSet write(VkDescriptorSetLayout layout, std::span<const Binding> kinds,
                 std::span<const BufferRange> buffers, BindingScope scope, Stage stage,
                 const std::string& shader);
  // Keeps the pools alive past this object: for sets a submission that never finished may
  // still read.
  void abandon() { pools_.clear(); }

 private:
  VkDescriptorSet allocate(VkDescriptorSetLayout layout);

  Device& device_;
  std::vector<VkDescriptorPool> pools_;
};

}  // namespace vkg
