#include "synthetic/synthetic.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "audio/analysis.h"
#include "audio/clock.h"
#include "audio/prosody.h"
#include "audio/resample.h"
#include "audio/write_wav.h"
#include "body/motion.h"
#include "body/procedural.h"
#include "io/atomic_file.h"
#include "io/atomic_folder.h"
#include "io/error.h"
#include "io/scratch_folder.h"
#include "synthetic/espeak.h"
#include "synthetic/gesture_rules.h"
#include "synthetic/grammar.h"
#include "synthetic/random.h"

namespace vkg::synthetic {
namespace {

constexpr double kMinPause = 0.2, kMaxPause = 1.5;  // between phrases, seconds
constexpr int kMinRate = 130, kMaxRate = 190;       // words per minute
constexpr int kMinPitch = 35, kMaxPitch = 65;

struct Clip {
  std::vector<float> samples;
  int rate = 0;
  std::vector<std::string> sentences;
};

// espeak-ng pads its output with silence (about 0.35 s at the end); trimming it to 20 ms
// each side makes the pauses between phrases the ones drawn.
void trim_silence(std::vector<float>& x, int rate) {
  constexpr float kQuiet = 1e-3f;  // -60 dBFS
  const auto margin = size_t(0.02 * rate);
  size_t first = 0, last = x.size();
  while (first < x.size() && std::abs(x[first]) < kQuiet) ++first;
  while (last > first && std::abs(x[last - 1]) < kQuiet) --last;
  first = first > margin ? first - margin : 0;
  last = std::min(x.size(), last + margin);
  x = std::vector<float>(x.begin() + long(first), x.begin() + long(last));
}

// Phrases with silence between them until the clip is at least `target` seconds long (and
// at most kMaxClipSeconds unless its first phrase is longer).
Clip speak_clip(const Style& style, Random& r, double target, const std::filesystem::path& scratch,
                const std::string& espeak) {
  Clip clip;
  auto silence = [&](double seconds) {
    clip.samples.insert(clip.samples.end(), size_t(std::lround(seconds * clip.rate)), 0.0f);
  };
  size_t before_pause = 0;
  while (true) {
    Utterance u;
    u.text = compose_sentence(r);
    if (r.chance(0.25)) u.text.append(" ").append(compose_sentence(r));
    u.voice = style.voice;
    u.words_per_minute =
        std::clamp(style.words_per_minute + r.integer(-12, 12), kMinRate, kMaxRate);
    u.pitch = std::clamp(style.pitch + r.integer(-5, 5), kMinPitch, kMaxPitch);
    const double pause = r.uniform(kMinPause, kMaxPause);
    audio::Audio phrase = speak(u, scratch, espeak);
    if (clip.rate == 0) {
      clip.rate = phrase.sample_rate;
      silence(r.uniform(0.2, 0.5));
    } else if (phrase.sample_rate != clip.rate) {
      phrase.samples = audio::resample(phrase.samples, phrase.sample_rate, clip.rate);
    }
    trim_silence(phrase.samples, clip.rate);
    const double now = double(clip.samples.size()) / clip.rate;
    const double length = double(phrase.samples.size()) / clip.rate;
    if (!clip.sentences.empty() && now + length + 0.3 > kMaxClipSeconds) {
      clip.samples.resize(before_pause);  // no phrase follows this pause
      break;
    }
    clip.samples.insert(clip.samples.end(), phrase.samples.begin(), phrase.samples.end());
    clip.sentences.push_back(u.text);
    if (double(clip.samples.size()) / clip.rate + 0.3 >= target) break;
    before_pause = clip.samples.size();
    silence(pause);
  }
  silence(0.3);
  return clip;
}

nlohmann::ordered_json style_json(const Style& s) {
  nlohmann::ordered_json j;
  j["voice"] = s.voice;
  j["words_per_minute"] = s.words_per_minute;
  j["pitch"] = s.pitch;
  j["betas"] = s.betas;
  j["dominant_hand"] = s.dominant_hand == body::Side::Left ? "left" : "right";
  j["amplitude"] = s.amplitude;
  j["spread"] = s.spread;
  j["forward"] = s.forward;
  j["rest_elbow"] = s.rest_elbow;
  j["ready_elbow"] = s.ready_elbow;
  j["tempo"] = s.tempo;
  j["beat_probability"] = s.beat_probability;
  j["both_hands"] = s.both_hands;
  j["other_hand"] = s.other_hand;
  j["nod"] = s.nod;
  j["jaw_gain"] = s.jaw_gain;
  j["lean"] = s.lean;
  j["sway"] = s.sway;
  j["breaths_per_minute"] = s.breaths_per_minute;
  j["hand_curl"] = s.hand_curl;
  return j;
}

// A folder that already holds a speaker would end up mixing two of them (an older run's
// extra clips would stay beside the new ones), so it is refused rather than overwritten.
void refuse_existing_speaker(const std::filesystem::path& out) {
  std::error_code ec;
  if (!std::filesystem::is_directory(out, ec)) return;
  for (const auto& entry : std::filesystem::directory_iterator(out, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    if (name == "speaker.json" || (name.rfind("clip_", 0) == 0 && (ext == ".wav" || ext == ".npz")))
      throw InputError(out.string() + ": already holds a speaker (" + name +
                       "); give an empty or new folder");
  }
}

body::Model load(const SpeakerOptions& o) {
  if (o.model_path.empty()) return body::load_procedural_model();
  return body::load_model(o.model_path);
}

}  // namespace

SpeakerSummary make_speaker(const SpeakerOptions& o,
                            const std::function<void(const ClipSummary&)>& progress) {
  if (!(std::isfinite(o.minutes) && o.minutes > 0 && o.minutes <= 600))
    throw InputError("--minutes must be in (0, 600], got " + std::to_string(o.minutes));
  if (o.out.empty()) throw InputError("--out: an output folder is needed");
  const body::Model model = load(o);
  refuse_existing_speaker(o.out);
  // The speaker appears whole or not at all (an interrupted run leaves no clips without
  // speaker.json); espeak-ng works in a private folder, so its files never land among them.
  io::AtomicFolder folder(o.out);
  const io::ScratchFolder scratch("vkgesture-speaker-");

  SpeakerSummary summary;
  summary.style = draw_style(o.seed);
  Random clips_random = Random(o.seed).fork(0xc11b);
  const double total = o.minutes * 60;
  for (int index = 0; summary.seconds < total; ++index) {
    Random r = clips_random.fork(uint64_t(index));
    const double remaining = total - summary.seconds;
    const double target =
        std::clamp(std::min(r.uniform(kMinClipSeconds, kMaxClipSeconds), remaining),
                   kMinClipSeconds, kMaxClipSeconds);
    Clip clip = speak_clip(summary.style, r, target, scratch.path(), o.espeak);

    const audio::Clock clock(30, clip.rate, int64_t(clip.samples.size()));
    const std::vector<float> speech = audio::resample(clip.samples, clip.rate, audio::kSpeechRate);
    const audio::Prosody prosody = audio::analyze_prosody(speech);
    RuleOptions rules;
    rules.standing = o.standing;
    rules.clip_seed = uint64_t(index);
    const body::Motion motion = motion_from_prosody(prosody, clock, summary.style, model, rules);

    char name[32];
    std::snprintf(name, sizeof name, "clip_%03d", index);
    audio::write_wav(folder.temp_path() / (std::string(name) + ".wav"), clip.samples, clip.rate);
    body::write_motion(folder.temp_path() / (std::string(name) + ".npz"), motion);
    ClipSummary c{name, clock.duration(), motion.frames, clip.sentences};
    summary.seconds += c.seconds;
    summary.clips.push_back(c);
    if (progress) progress(c);
  }

  nlohmann::ordered_json j;
  j["generator"] = "vkgesture make-speaker";
  j["seed"] = o.seed;
  j["minutes_requested"] = o.minutes;
  j["seconds"] = summary.seconds;
  j["standing"] = o.standing;
  j["model"] = o.model_path.empty() ? "procedural" : o.model_path;
  j["fps"] = 30;
  j["camera"] = {{"focal_px", 5000},
                 {"width", 1080},
                 {"height", 1080},
                 {"depth_m", kDepth},
                 {"axes", "OpenCV: x right, y down, z forward"}};
  j["style"] = style_json(summary.style);
  for (const RuleRow& row : rule_table())
    j["rules"].push_back({{"part", row.part}, {"follows", row.follows}, {"rule", row.rule}});
  for (const ClipSummary& c : summary.clips)
    j["clips"].push_back({{"name", c.name},
                          {"seconds", c.seconds},
                          {"frames", c.frames},
                          {"sentences", c.sentences}});
  const std::string text = j.dump(2) + "\n";
  io::write_file_atomic(folder.temp_path() / "speaker.json",
                        std::as_bytes(std::span(text.data(), text.size())));
  folder.commit();
  return summary;
}

}  // namespace vkg::synthetic
