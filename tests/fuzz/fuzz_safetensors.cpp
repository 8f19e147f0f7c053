// libFuzzer target: .safetensors bytes through the parser (the reference loader's rules),
// every F32 tensor read as values, and whatever parses written back and parsed again: the
// writer must give a file the reader accepts with the same tensors and metadata.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "io/error.h"
#include "io/safetensors.h"

namespace {

bool same(const vkg::io::SafeTensors& a, const vkg::io::SafeTensors& b) {
  if (a.metadata != b.metadata || a.tensors.size() != b.tensors.size()) return false;
  for (size_t i = 0; i < a.tensors.size(); ++i) {
    const auto &x = a.tensors[i], &y = b.tensors[i];
    if (x.name != y.name || x.dtype != y.dtype || x.shape != y.shape || x.data != y.data)
      return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  vkg::io::SafeTensors file;
  try {
    file = vkg::io::parse_safetensors(bytes, "input");
  } catch (const vkg::InputError&) {
    return 0;
  }
  for (const auto& tensor : file.tensors) {
    if (tensor.dtype != "F32") continue;
    try {
      vkg::io::read_f32(tensor, tensor.shape, "input");
    } catch (const vkg::InputError&) {
    }
  }
  // Not an InputError: a file the writer made must read back.
  const auto again = vkg::io::parse_safetensors(vkg::io::serialize_safetensors(file), "rewritten");
  if (!same(file, again)) {
    std::fprintf(stderr, "safetensors: a parsed file written back reads differently\n");
    std::abort();
  }
  return 0;
}
