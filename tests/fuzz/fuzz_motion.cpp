// libFuzzer target: motion files, both hand conventions, and the coefficient choice.
#include <cstdint>

#include "body/motion.h"
#include "io/error.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto path = vkg::fuzz::scratch_file(data, size, ".npz");
  for (int variant = 0; variant < 2; ++variant) {
    try {
      vkg::body::MotionReadOptions options;
      if (variant == 1) options.hands = vkg::body::HandConvention::Relative;
      vkg::body::Motion m = vkg::body::read_motion(path, options);
      vkg::body::choose_coefficients({10, 10}, m);
      vkg::body::choose_coefficients({300, 100}, m);
    } catch (const vkg::InputError&) {
    }
  }
  return 0;
}
