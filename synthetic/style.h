#pragma once
// A synthetic speaker's personality: constants drawn once from the seed, so that two seeds
// are two recognisably different people (handedness, how big and where their gestures are,
// how they sit, how fast they move, their voice), while each gesture still varies.
#include <array>
#include <cstdint>
#include <string>

#include "body/model.h"

namespace vkg::synthetic {

struct Style {
  uint64_t seed = 0;
  // Voice (espeak-ng): a voice and variant, the middle of the speaking rate (words per
  // minute) and of the pitch (espeak's 0-99 scale); each phrase varies around them.
  std::string voice;
  int words_per_minute = 160;
  int pitch = 50;
  // Body shape: the first ten betas.
  std::array<double, 10> betas{};

  body::Side dominant_hand = body::Side::Right;
  double amplitude = 1;           // scale of the beat strokes (elbow, wrist, fingers)
  double spread = 0.3;            // how far from the body the hands work: shoulder abduction, rad
  double forward = 0.3;           // upper arm raised forward in the ready pose, rad
  double rest_elbow = 1.3;        // elbow flexion at rest (hands on the lap), rad
  double ready_elbow = 1.6;       // elbow flexion while speaking, rad
  double tempo = 1;               // >1: quicker preparation and retraction
  double beat_probability = 0.8;  // chance that a stressed syllable gets a stroke
  double both_hands = 0.3;        // chance that a stroke uses both hands
  double other_hand = 0.15;       // chance that a one-handed stroke uses the other hand
  double nod = 0.1;               // head nod on a pitch accent, rad
  double jaw_gain = 0.3;          // jaw opening at full loudness, rad
  double lean = 0.05;             // forward lean of the spine while speaking, rad
  double sway = 0.03;             // idle sway of spine and neck, rad
  double breaths_per_minute = 15;
  double hand_curl = 0.4;  // finger curl at rest, 0 (open) .. 1
};

// Deterministic for the seed.
Style draw_style(uint64_t seed);

}  // namespace vkg::synthetic
