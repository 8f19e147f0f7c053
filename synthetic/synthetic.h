#pragma once
// `vkgesture make-speaker`: a synthetic speaker folder. Clips of 4-20 s of espeak-ng speech
// (phrases from the grammar with pauses of 0.2-1.5 s between them), each with the motion its
// own audio implies by the gesture rules, until the requested total is reached:
//   DIR/clip_NNN.wav   16-bit PCM mono at espeak-ng's rate
//   DIR/clip_NNN.npz   the AMASS/BEAT2 motion at 30 fps, audio::Clock(30, rate, n).frames()
//   DIR/speaker.json   seed, style constants, the rule table, the clips and their sentences
// The files are written into a folder beside DIR and renamed in together at the end, so an
// interrupted or failed run leaves nothing (espeak-ng works in a private scratch folder);
// the same options give byte-identical files.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "body/model.h"
#include "synthetic/style.h"

namespace vkg::synthetic {

struct SpeakerOptions {
  std::filesystem::path out;
  double minutes = 3;
  uint64_t seed = 0;
  bool standing = false;
  std::string model_path;  // empty: the built-in procedural model
  std::string espeak = "espeak-ng";
};

struct ClipSummary {
  std::string name;
  double seconds = 0;
  int frames = 0;
  std::vector<std::string> sentences;
};

struct SpeakerSummary {
  Style style;
  std::vector<ClipSummary> clips;
  double seconds = 0;
};

inline constexpr double kMinClipSeconds = 4;
inline constexpr double kMaxClipSeconds = 20;

// Throws vkg::InputError on bad options (minutes not positive, an unreadable model, an
// output folder that already holds a speaker).
// `progress` is told after each clip.
SpeakerSummary make_speaker(const SpeakerOptions& options,
                            const std::function<void(const ClipSummary&)>& progress = {});

}  // namespace vkg::synthetic
