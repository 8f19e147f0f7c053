// Lets one header declare a push-constant block for both the shader and the C++ that fills
// it, so the two cannot drift apart. In GLSL a block
//   VKG_PUSH_BEGIN(ConvPush) uint N, C; float eps; VKG_PUSH_END(ConvPush)
// reads `layout(push_constant) uniform ConvPush { ... } p;`; in C++ it is the struct
// vkg::shader::ConvPush with the same members in the same order. Members are 4-byte
// scalars only (uint, int, float), so std430 and the C++ layout agree member for member.
#ifndef VKG_SHADERS_PUSH_BLOCK_H
#define VKG_SHADERS_PUSH_BLOCK_H

#ifdef __cplusplus
#include <cstdint>
#include <type_traits>
namespace vkg::shader {
using uint = std::uint32_t;
}  // namespace vkg::shader
#define VKG_PUSH_BEGIN(name) \
  namespace vkg::shader {    \
  struct name {
#define VKG_PUSH_END(name)                                                 \
  }                                                                        \
  ;                                                                        \
  static_assert(std::is_standard_layout_v<name> && sizeof(name) % 4 == 0); \
  }
#else
#define VKG_PUSH_BEGIN(name) layout(push_constant) uniform name {
#define VKG_PUSH_END(name) \
  }                        \
  p;
#endif

#endif
