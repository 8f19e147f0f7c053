#pragma once
// Recording one kernel: launch() takes the kernel's bindings as (tensor, access) pairs, its
// specialization constants, its push-constant block (declared in shaders/common/*_push.h,
// shared with the shader) and its grid. Each tensor binds only its own bytes; the block's
// element-offset members named by the bindings are filled in with where each tensor starts
// inside its binding, so an op never computes those itself.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "nn/tensor.h"
#include "runtime/device.h"
#include "runtime/recorder.h"

namespace vkg::nn {

// One binding: a tensor (or a recording's scratch range) and the access its shader declares.
// A tensor without a buffer (an absent bias) binds a stand-in the kernel does not touch in
// that configuration. `offset`, when given, points at the push block's member that receives
// the tensor's first element counted from the start of its binding.
struct Arg {
  Arg(const Tensor& t, Binding access, uint32_t* element_offset = nullptr)
      : kind(access), offset(element_offset) {
    if (t.buffer) range = t.range();
  }
  Arg(const BufferRange& r, Binding access, uint32_t* element_offset = nullptr)
      : range(r), kind(access), offset(element_offset) {}
  std::optional<BufferRange> range;
  Binding kind;
  uint32_t* offset;
};

template <typename Push>
void launch(Recording& rec, const char* shader, const std::vector<Arg>& args,
            std::vector<uint32_t> constants, Push& push, Groups groups, std::string label) {
  const DeviceInfo& info = rec.device().info();
  PipelineDesc desc{shader, {}, std::move(constants), uint32_t(sizeof(Push))};
  std::vector<BufferRange> ranges;
  ranges.reserve(args.size());
  auto* begin = reinterpret_cast<const unsigned char*>(&push);
  for (const Arg& a : args) {
    BufferRange r = a.range ? *a.range : rec.unused_binding(a.kind);
    if (a.offset) {
      auto* at = reinterpret_cast<const unsigned char*>(a.offset);
      if (at < begin || at + sizeof(uint32_t) > begin + sizeof(Push))
        throw std::logic_error(std::string(shader) + ": an element offset outside the push block");
      *a.offset = a.range ? binding_element_offset(info, a.kind, r) : 0;
    }
    desc.bindings.push_back(a.kind);
    ranges.push_back(r);
  }
  const Pipeline& pipeline = rec.device().pipelines().get(desc);
  rec.dispatch(pipeline, ranges, groups, &push, sizeof(Push), std::move(label));
}

// The floats a texel binding of `t` spans (its view), to check against the device's limit
// with the op's name before the recorder refuses it.
inline void check_texel_limit(const Device& device, const char* op, const char* name,
                              const BufferRange& r) {
  BindingExtent e = binding_extent(device.info(), Binding::TexelFloat, r);
  uint64_t floats = (e.end - e.begin) / 4;
  if (floats > device.info().max_texel_buffer_elements)
    throw std::invalid_argument(std::string(op) + ": " + name + " spans " + std::to_string(floats) +
                                " floats, more than this device's texel-buffer limit of " +
                                std::to_string(device.info().max_texel_buffer_elements));
}

inline void check_texel_limit(const Device& device, const char* op, const char* name,
                              const Tensor& t) {
  if (t.buffer) check_texel_limit(device, op, name, t.range());
}

// Workgroup counts for the grid-stride elementwise kernels (local size 256): enough groups
// to cover `count` once, capped so a big tensor loops instead of launching more. A GPU
// keeps 1024 groups; a CPU driver runs one workgroup per thread at a time and pays for each
// (a few microseconds on lavapipe), so it gets 16 per core: the bench's elementwise rows
// ran 2.7x faster with 32 groups on two cores than with 1024 (LeakyReLU; Adam the same).
inline Groups grid_stride_groups(const Device& device, uint64_t count) {
  uint64_t cap = device.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU
                     ? 16 * uint64_t(std::max(1u, std::thread::hardware_concurrency()))
                     : 1024;
  return {static_cast<uint32_t>(std::clamp<uint64_t>((count + 255) / 256, 1, cap))};
}

}  // namespace vkg::nn
