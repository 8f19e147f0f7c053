#include "runtime/spirv.h"

#include <stdexcept>
#include <string>

namespace vkg {

std::span<const uint32_t> find_shader(std::string_view name) {
  for (const EmbeddedShader& shader : embedded_shaders())
    if (name == shader.name) return shader.words;
  throw std::runtime_error("shader '" + std::string(name) + "' is not embedded in this build");
}

}  // namespace vkg
