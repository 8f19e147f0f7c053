// libFuzzer target: the audio loader (libsndfile behind our own checks), WAV and FLAC.
#include <cstdint>

#include "audio/decode.h"
#include "io/error.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The first byte picks the extension libsndfile is shown; the content decides the format.
  const char* suffix = size > 0 && (data[0] & 1) ? ".flac" : ".wav";
  auto path = vkg::fuzz::scratch_file(data, size, suffix);
  try {
    vkg::audio::probe(path);
    // A cap within libFuzzer's memory limit: 16M samples, 64 MB.
    vkg::audio::decode(path, int64_t{1} << 24);
  } catch (const vkg::InputError&) {
  }
  return 0;
}
