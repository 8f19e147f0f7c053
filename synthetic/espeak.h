#pragma once
// Speech from espeak-ng, run as a separate process (the `espeak-ng` Debian package): text
// in, mono samples out at espeak-ng's own rate (22050 Hz).
#include <filesystem>
#include <string>

#include "audio/decode.h"

namespace vkg::synthetic {

struct Utterance {
  std::string text;
  std::string voice;  // "en-us+m3": language and variant
  int words_per_minute = 160;
  int pitch = 50;  // 0..99
};

// Runs `program` (espeak-ng by default, found on PATH) with the text in a file under
// `scratch`. Throws naming the Debian package when the program is missing, and with its exit
// status when it fails or writes no audio.
audio::Audio speak(const Utterance& utterance, const std::filesystem::path& scratch,
                   const std::string& program = "espeak-ng");

}  // namespace vkg::synthetic
