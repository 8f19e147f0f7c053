// libFuzzer target: .npz archives (libzip + npy), every member read and converted.
#include <cstdint>

#include "io/error.h"
#include "io/npz.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto path = vkg::fuzz::scratch_file(data, size, ".npz");
  try {
    vkg::io::NpzReader npz(path);
    for (const auto& key : npz.keys()) {
      try {
        npz.header(key);
        vkg::io::Array a = npz.read(key);
        if (a.dtype[1] == 'U' || a.dtype[1] == 'S')
          vkg::io::to_string_value(a, key);
        else
          vkg::io::to_double(a, key);
      } catch (const vkg::InputError&) {
      }
    }
  } catch (const vkg::InputError&) {
  }
  return 0;
}
