// libFuzzer target: .npy parsing and every conversion of what parses.
#include <cstdint>
#include <string_view>

#include "io/error.h"
#include "io/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    vkg::io::Array a = vkg::io::parse_npy(bytes, "fuzz.npy");
    if (a.dtype[1] == 'U' || a.dtype[1] == 'S') {
      vkg::io::to_string_value(a, "fuzz.npy");
    } else {
      vkg::io::to_double(a, "fuzz.npy");
      vkg::io::to_float(a, "fuzz.npy");
      if (a.dtype[1] != 'f') vkg::io::to_int(a, "fuzz.npy");
    }
    vkg::io::parse_npy(vkg::io::serialize_npy(a), "again.npy");
  } catch (const vkg::InputError&) {
  }
  return 0;
}
