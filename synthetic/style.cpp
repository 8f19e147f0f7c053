#include "synthetic/style.h"

#include <array>

#include "synthetic/random.h"

namespace vkg::synthetic {
namespace {

// English voices of espeak-ng and voice variants (male and female) that read the grammar
// clearly; any pair of them makes a voice ("en-us+m3").
constexpr std::array<const char*, 5> kLanguages = {"en-us", "en-gb", "en-gb-scotland", "en-gb-x-rp",
                                                   "en-029"};
constexpr std::array<const char*, 10> kVariants = {"m1", "m2", "m3", "m4", "m7",
                                                   "f1", "f2", "f3", "f4", "f5"};

}  // namespace

Style draw_style(uint64_t seed) {
  Random r = Random(seed).fork(0x5757);
  Style s;
  s.seed = seed;
  s.voice = std::string(kLanguages[size_t(r.integer(0, int(kLanguages.size()) - 1))]) + "+" +
            kVariants[size_t(r.integer(0, int(kVariants.size()) - 1))];
  s.words_per_minute = r.integer(140, 180);
  s.pitch = r.integer(40, 60);
  for (double& b : s.betas) b = r.uniform(-1.5, 1.5);
  s.dominant_hand = r.chance(0.75) ? body::Side::Right : body::Side::Left;
  s.amplitude = r.uniform(0.6, 1.4);
  s.spread = r.uniform(0.05, 0.3);
  s.forward = r.uniform(0.1, 0.4);
  s.rest_elbow = r.uniform(0.9, 1.2);
  s.ready_elbow = s.rest_elbow + r.uniform(0.15, 0.4);
  s.tempo = r.uniform(0.8, 1.25);
  s.beat_probability = r.uniform(0.7, 0.95);
  s.both_hands = r.uniform(0.1, 0.5);
  s.other_hand = r.uniform(0.05, 0.3);
  s.nod = r.uniform(0.05, 0.15);
  s.jaw_gain = r.uniform(0.22, 0.38);
  s.lean = r.uniform(0.0, 0.12);
  s.sway = r.uniform(0.015, 0.05);
  s.breaths_per_minute = r.uniform(12, 18);
  s.hand_curl = r.uniform(0.2, 0.6);
  return s;
}

}  // namespace vkg::synthetic
