#pragma once
// The synthetic speaker's rules: a motion made from the prosody of its own speech
// (audio/prosody.h), never from the text. docs/synthetic-speaker.md lists them; in short:
//   jaw and expression 0-1   follow the smoothed loudness (jaw = gain x loudness)
//   beat strokes             at stressed onsets: preparation (raise) 150-250 ms before, the
//                            stroke's apex (the hand's lowest point, speed ~0) at the onset,
//                            a hold of 80-150 ms, then retraction; elbow, shoulder, wrist and
//                            fingers; amplitude from the syllable's loudness
//   head nods, brow raise    on pitch accents
//   spine, neck, collars     slow idle sway and breathing
//   rest                     hands back toward the lap in pauses longer than 0.8 s
//   standing                 weight shifts move the pelvis while the feet stay planted
// with per-gesture random choices (which hand, whether a beat gets a stroke, amplitude,
// timing, direction), so that the same speech can be gestured in many ways.
#include <cstdint>
#include <string>
#include <vector>

#include "audio/clock.h"
#include "audio/prosody.h"
#include "body/model.h"
#include "body/motion.h"
#include "synthetic/style.h"

namespace vkg::synthetic {

// The default fitting camera: focal 5000 px, 1080 x 1080, principal point centred, at the
// origin looking along +z (OpenCV axes). The speaker sits kDepth metres away with the
// point kFramingHeight above the pelvis in the image centre, so that the body from the
// pelvis to the top of the head (about 0.86 m) spans some 860 px.
inline constexpr double kDepth = 5.0;
inline constexpr double kFramingHeight = 0.43;
inline constexpr double kPauseForRest = 0.8;  // seconds

struct RuleOptions {
  bool standing = false;
  uint64_t clip_seed = 0;  // per-gesture variation
};

// A motion with exactly clock.frames() frames at clock.fps(): poses (global orientation
// facing the camera), translation (camera coordinates), the style's betas and 10 expression
// coefficients. `model` gives the rest joints (pelvis, leg length) and the hand mean.
body::Motion motion_from_prosody(const audio::Prosody& prosody, const audio::Clock& clock,
                                 const Style& style, const body::Model& model,
                                 const RuleOptions& options);

// One row of the rule table: body part, what it follows, the rule in words.
struct RuleRow {
  std::string part, follows, rule;
};
const std::vector<RuleRow>& rule_table();

}  // namespace vkg::synthetic
