// vkgesture make-speaker: a synthetic speaker folder (synthetic/synthetic.h).
#include <unistd.h>
#include <cstdio>
#include <memory>
#include <string>

#include "synthetic/synthetic.h"
#include "tools/commands.h"

namespace vkg::cli {

void add_make_speaker(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "make-speaker",
      "Write a synthetic speaker: espeak-ng speech and the motion its audio implies");
  auto options = std::make_shared<synthetic::SpeakerOptions>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("--out", *out, "Destination folder")->required();
  cmd->add_option("--minutes", options->minutes, "Total length of speech (clips of 4-20 s)")
      ->capture_default_str();
  cmd->add_option("--seed", options->seed, "The speaker: style, voice, sentences, gestures")
      ->capture_default_str();
  cmd->add_option("--model", options->model_path,
                  "SMPL-X body model .npz (default: the built-in procedural model)");
  cmd->add_flag("--standing", options->standing,
                "A standing speaker: weight shifts move the pelvis, feet planted");
  cmd->callback([options, out] {
    options->out = *out;
    const bool terminal = isatty(fileno(stderr));
    const auto summary = synthetic::make_speaker(*options, [&](const synthetic::ClipSummary& c) {
      if (terminal) std::fprintf(stderr, "\r%s: %.1f s", c.name.c_str(), c.seconds);
    });
    if (terminal) std::fprintf(stderr, "\n");
    std::printf("wrote %s: %zu clips, %.1f s of speech, voice %s, %s hand, seed %llu\n",
                out->c_str(), summary.clips.size(), summary.seconds, summary.style.voice.c_str(),
                summary.style.dominant_hand == body::Side::Left ? "left" : "right",
                static_cast<unsigned long long>(options->seed));
  });
}

}  // namespace vkg::cli
