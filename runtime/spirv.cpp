#include "runtime/spirv.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace vkg {
namespace {

// The opcodes, decorations and storage classes of the SPIR-V specification used here.
constexpr uint32_t kMagic = 0x07230203;
constexpr uint32_t kOpTypeImage = 25, kOpTypeSampledImage = 27, kOpTypeStruct = 30,
                   kOpTypePointer = 32, kOpVariable = 59, kOpDecorate = 71, kOpMemberDecorate = 72;
constexpr uint32_t kDecorationBufferBlock = 3, kDecorationNonWritable = 24,
                   kDecorationNonReadable = 25, kDecorationBinding = 33,
                   kDecorationDescriptorSet = 34;
constexpr uint32_t kStorageUniformConstant = 0, kStorageUniform = 2, kStorageStorageBuffer = 12;
constexpr uint32_t kDimBuffer = 5;

struct Decorations {
  bool non_writable = false, non_readable = false, buffer_block = false;
  int64_t binding = -1, set = 0;
};

}  // namespace

std::span<const uint32_t> find_shader(std::string_view name) {
  for (const EmbeddedShader& shader : embedded_shaders())
    if (name == shader.name) return shader.words;
  throw std::runtime_error("shader '" + std::string(name) + "' is not embedded in this build");
}

std::vector<ShaderBinding> reflect_bindings(std::span<const uint32_t> words) {
  if (words.size() < 5 || words[0] != kMagic)
    throw std::invalid_argument("reflect_bindings: not a SPIR-V module");
  std::map<uint32_t, Decorations> decorations;
  std::map<uint32_t, std::pair<size_t, size_t>>
      member_flags;  // struct -> (NonWritable, NonReadable)
  std::map<uint32_t, size_t> struct_members;
  std::map<uint32_t, std::pair<uint32_t, uint32_t>> pointers;  // id -> (storage class, pointee)
  std::set<uint32_t> buffer_images, texel_buffers;
  std::vector<std::pair<uint32_t, uint32_t>> variables;  // (pointer type, id)
  for (size_t at = 5; at < words.size();) {
    uint32_t count = words[at] >> 16, op = words[at] & 0xffff;
    if (count == 0 || at + count > words.size())
      throw std::invalid_argument("reflect_bindings: truncated instruction");
    const uint32_t* w = &words[at];
    if (op == kOpDecorate && count >= 3) {
      Decorations& d = decorations[w[1]];
      if (w[2] == kDecorationNonWritable) d.non_writable = true;
      if (w[2] == kDecorationNonReadable) d.non_readable = true;
      if (w[2] == kDecorationBufferBlock) d.buffer_block = true;
      if (w[2] == kDecorationBinding && count >= 4) d.binding = w[3];
      if (w[2] == kDecorationDescriptorSet && count >= 4) d.set = w[3];
    } else if (op == kOpMemberDecorate && count >= 4) {
      if (w[3] == kDecorationNonWritable) ++member_flags[w[1]].first;
      if (w[3] == kDecorationNonReadable) ++member_flags[w[1]].second;
    } else if (op == kOpTypeStruct && count >= 2) {
      struct_members[w[1]] = count - 2;
    } else if (op == kOpTypeImage && count >= 4 && w[3] == kDimBuffer) {
      buffer_images.insert(w[1]);
    } else if (op == kOpTypeSampledImage && count >= 3 && buffer_images.count(w[2])) {
      texel_buffers.insert(w[1]);
    } else if (op == kOpTypePointer && count >= 4) {
      pointers[w[1]] = {w[2], w[3]};
    } else if (op == kOpVariable && count >= 4) {
      variables.push_back({w[1], w[2]});
    }
    at += count;
  }

  std::vector<ShaderBinding> out;
  for (auto [type, id] : variables) {
    const Decorations& d = decorations[id];
    auto pointer = pointers.find(type);
    if (d.binding < 0 || d.set != 0 || pointer == pointers.end()) continue;
    auto [storage, pointee] = pointer->second;
    ShaderBinding b;
    b.binding = static_cast<uint32_t>(d.binding);
    b.storage_buffer = storage == kStorageStorageBuffer ||
                       (storage == kStorageUniform && decorations[pointee].buffer_block);
    b.texel_buffer = storage == kStorageUniformConstant && texel_buffers.count(pointee);
    // A block counts as readonly / writeonly when the variable, or every member, says so.
    size_t members = struct_members.count(pointee) ? struct_members[pointee] : 0;
    auto [non_writable, non_readable] = member_flags[pointee];
    b.non_writable = d.non_writable || (members && non_writable == members);
    b.non_readable = d.non_readable || (members && non_readable == members);
    // Variables aliasing one binding (a float and a vec4 view of the same buffer) are one
    // binding: readonly or writeonly only if every view is.
    auto same = std::find_if(out.begin(), out.end(),
                             [&](const ShaderBinding& o) { return o.binding == b.binding; });
    if (same == out.end()) {
      out.push_back(b);
      continue;
    }
    if (same->storage_buffer != b.storage_buffer || same->texel_buffer != b.texel_buffer)
      throw std::invalid_argument("reflect_bindings: binding " + std::to_string(b.binding) +
                                  " is declared as two kinds of descriptor");
    same->non_writable = same->non_writable && b.non_writable;
    same->non_readable = same->non_readable && b.non_readable;
  }
  std::sort(out.begin(), out.end(),
            [](const ShaderBinding& a, const ShaderBinding& b) { return a.binding < b.binding; });
  return out;
}

}  // namespace vkg
