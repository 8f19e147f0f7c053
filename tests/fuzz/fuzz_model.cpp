// libFuzzer target: the SMPL-X model loader (and the header-only column count).
#include <cstdint>

#include "body/model.h"
#include "io/error.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto path = vkg::fuzz::scratch_file(data, size, ".npz");
  try {
    vkg::body::shape_columns(path);
  } catch (const vkg::InputError&) {
  }
  try {
    vkg::body::load_model(path);
  } catch (const vkg::InputError&) {
  }
  return 0;
}
