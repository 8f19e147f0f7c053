// libFuzzer target: a speaker folder as train --data reads it (speaker/dataset.h): one clip's
// motion and speech, the speech as a WAV or as imported features (.npy), through to the
// normalisation, body basis and windows. Input: a flag byte (bit 0: the speech is .npy), the
// motion's length (4 bytes, little-endian), the motion (.npz), then the speech.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "body/procedural.h"
#include "io/error.h"
#include "speaker/dataset.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

void write(const std::filesystem::path& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const vkg::body::Model model = vkg::body::load_procedural_model();
  if (size < 5) return 0;
  uint32_t motion_size = 0;
  std::memcpy(&motion_size, data + 1, 4);
  const size_t rest = size - 5;
  if (motion_size > rest) motion_size = uint32_t(rest);
  // Emptied of the last input's clip.
  const std::filesystem::path speaker = vkg::fuzz::scratch_folder() / "speaker";
  std::filesystem::remove_all(speaker);
  std::filesystem::create_directories(speaker);
  write(speaker / "clip.npz", data + 5, motion_size);
  write(speaker / ((data[0] & 1) ? "clip.npy" : "clip.wav"), data + 5 + motion_size,
        rest - motion_size);
  try {
    vkg::speaker::Dataset::load(speaker, model);
  } catch (const vkg::InputError&) {
  }
  return 0;
}
