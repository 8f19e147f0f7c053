#include "metrics/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "audio/analysis.h"
#include "audio/clock.h"
#include "audio/decode.h"
#include "audio/features.h"
#include "audio/onsets.h"
#include "audio/prosody.h"
#include "audio/resample.h"
#include "io/error.h"
#include "metrics/face_vertices.h"
#include "metrics/metrics.h"
#include "speaker/clip_reader.h"
#include "speaker/dataset.h"
#include "speaker/motion_resample.h"
#include "speaker/motion_vector.h"

namespace vkg::metrics {
namespace fs = std::filesystem;
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

body::Motion read_at_30(const fs::path& path, const std::string& clip) {
  try {
    body::Motion m = body::read_motion(path, 0, 0);
    return m.frame_rate == speaker::kFrameRate ? m
                                               : speaker::resample_motion(m, speaker::kFrameRate);
  } catch (const std::runtime_error& e) {
    throw InputError("clip '" + clip + "': " + e.what());
  }
}

void trim(body::Motion& m, int frames) {
  const size_t E = size_t(m.expression_count());
  m.frames = frames;
  m.poses.resize(size_t(frames) * body::kFullPose);
  m.translation.resize(size_t(frames) * 3);
  m.expressions.resize(size_t(frames) * E);
}

void require_length(const std::string& clip, const std::string& what, int frames, int reference) {
  if (std::abs(frames - reference) > speaker::kLengthTolerance)
    throw InputError("clip '" + clip + "': " + what + " has " + std::to_string(frames) +
                     " frames at 30 fps and the reference " + std::to_string(reference) +
                     "; they may differ by at most " + std::to_string(speaker::kLengthTolerance));
}

fs::path member(const fs::path& set, const std::string& name, const std::string& ext) {
  return fs::is_directory(set) ? set / (name + ext) : set;
}

// `motion` repeated (or cut) to `frames` frames.
body::Motion tiled(const body::Motion& m, int frames, int offset) {
  body::Motion out = m;
  const size_t E = size_t(m.expression_count());
  out.frames = frames;
  out.poses.resize(size_t(frames) * body::kFullPose);
  out.translation.resize(size_t(frames) * 3);
  out.expressions.resize(size_t(frames) * E);
  for (int t = 0; t < frames; ++t) {
    const size_t s = size_t((t + offset) % m.frames);
    std::copy_n(m.poses.begin() + s * body::kFullPose, body::kFullPose,
                out.poses.begin() + size_t(t) * body::kFullPose);
    std::copy_n(m.translation.begin() + s * 3, 3, out.translation.begin() + size_t(t) * 3);
    std::copy_n(m.expressions.begin() + s * E, E, out.expressions.begin() + size_t(t) * E);
  }
  return out;
}

// Sums over clips of one column's metrics.
struct Accumulator {
  double face = 0, body = 0, hands = 0, pose = 0, joint = 0, velocity = 0, jitter = 0;
  double variance = 0, l1div = 0;
  double onset_bc = 0;
  long long onsets = 0;
  FaceErrorSums face_vertices;
  SeamSamples seams, unsmoothed_seams;
  long long frames = 0;
  double bc = 0;
  long long beats = 0, hits = 0;
  std::vector<double> frechet_rows, jaw, loudness;
  bool applies_to_reference = true;  // false for the reference column itself
};

// The evaluation's sums over clips, one Accumulator per column, and what the rows need
// beside them.
struct Evaluation {
  const body::Model& model;
  const speaker::SpeakerModel& s;
  body::JointSubset subset;
  bool audio, captured;
  std::vector<double> mean_speed;  // the reference's, per beat joint
  std::vector<Accumulator> acc;
  std::vector<double> reference_rows;
  double pairwise = 0;
  long long pairwise_frames = 0, frames = 0;

  // Clip `c` into every column; `next` is the clip whose motion is the other-clip column
  // (c itself when there is one clip).
  void add(const EvaluationClip& c, const EvaluationClip& next, const JointTrack& ref_track);
  void add_rows(EvaluationTable& table) const;
};

void Evaluation::add(const EvaluationClip& c, const EvaluationClip& next,
                     const JointTrack& ref_track) {
  const int D = s.layout.size();
  const int T = c.reference.frames;
  if (bool(c.captured_other) != captured)
    throw InputError("clip '" + c.name + "': " +
                     (captured ? "no captured motion of another clip, as the first clip has"
                               : "a captured motion of another clip, which the first lacks"));
  if (captured && (c.captured_other->frames <= 0 ||
                   c.captured_other->expression_count() != c.reference.expression_count()))
    throw InputError("clip '" + c.name + "': another clip's captured motion has " +
                     std::to_string(c.captured_other->frames) + " frames of " +
                     std::to_string(c.captured_other->expression_count()) +
                     " expressions; expected frames with the reference's " +
                     std::to_string(c.reference.expression_count()));
  frames += T;
  const std::vector<float> ref_params =
      speaker::normalise_parameters(s, speaker::encode_motion(s, c.reference));
  const std::vector<double> onsets = inner_onsets(c.onsets, c.duration);
  const std::vector<double> ref_rows = frechet_features(select_joints(ref_track, frechet_joints()));
  reference_rows.insert(reference_rows.end(), ref_rows.begin(), ref_rows.end());

  std::vector<double> mean_raw;
  for (int t = 0; t < T; ++t)
    mean_raw.insert(mean_raw.end(), s.params.mean.begin(), s.params.mean.end());
  const int other_offset = &next == &c ? T / 2 : 0;
  std::vector<body::Motion> columns = {c.generated.front(), c.reference,
                                       speaker::decode_parameters(s, mean_raw),
                                       tiled(next.reference, T, other_offset)};
  if (captured) columns.push_back(tiled(*c.captured_other, T, other_offset));
  const std::vector<int> seams = inference_seams(T);
  const FaceModel face(model, c.reference.betas);

  for (size_t k = 0; k < columns.size(); ++k) {
    Accumulator& a = acc[k];
    const std::vector<float> params =
        speaker::normalise_parameters(s, speaker::encode_motion(s, columns[k]));
    const JointTrack track =
        k == 1 ? ref_track : joint_track(model, subset, columns[k], upper_body_joints());
    const PartL1 l1 = part_l1(s.layout, ref_params, params);
    a.face += l1.face * T;
    a.body += l1.body * T;
    a.hands += l1.hands * T;
    a.pose += l1.pose * T;
    a.joint += joint_error_mm(ref_track, track) * T;
    a.velocity += velocity_error_mm_s(ref_track, track) * T;
    a.jitter += jitter(track) * T;
    a.variance += l1_variance(params, D) * T;
    a.l1div += l1_div(track) * T;
    if (k != 1) a.face_vertices.add(face_error_sums(face, c.reference, columns[k]));
    a.frames += T;
    const std::vector<double> rows = frechet_features(select_joints(track, frechet_joints()));
    a.frechet_rows.insert(a.frechet_rows.end(), rows.begin(), rows.end());
    a.seams.append(seam_samples(params, D, seams));
    if (k == 0 && c.unsmoothed)
      a.unsmoothed_seams.append(seam_samples(
          speaker::normalise_parameters(s, speaker::encode_motion(s, *c.unsmoothed)), D, seams));
    if (audio) {
      a.onset_bc += onset_beat_consistency_sum(
          onsets, joint_beats(select_joints(track, beat_joints()), mean_speed));
      a.onsets += (long long)onsets.size();
      const std::vector<double> beats = motion_beats(track);
      a.bc += beat_consistency_sum(c.beats, beats);
      a.hits += beat_hits(c.beats, beats);
      a.beats += (long long)c.beats.size();
      const std::vector<double> jaw = jaw_opening(columns[k].poses);
      a.jaw.insert(a.jaw.end(), jaw.begin(), jaw.end());
      a.loudness.insert(a.loudness.end(), c.loudness.begin(), c.loudness.end());
    }
  }
  if (c.generated.size() >= 2) {
    std::vector<std::vector<float>> sets;
    for (const body::Motion& g : c.generated)
      sets.push_back(speaker::normalise_parameters(s, speaker::encode_motion(s, g)));
    std::vector<std::span<const float>> spans(sets.begin(), sets.end());
    pairwise += pairwise_l1(spans) * T;
    pairwise_frames += T;
  }
}

void Evaluation::add_rows(EvaluationTable& table) const {
  const int F = 6 * int(frechet_joints().size());
  auto row = [&](std::string key, std::string label, auto value) {
    EvaluationTable::Row r{std::move(key), std::move(label), {}};
    for (const Accumulator& a : acc) r.values.push_back(value(a));
    table.rows.push_back(std::move(r));
  };
  auto vs_reference = [](auto value) {
    return [value](const Accumulator& a) { return a.applies_to_reference ? value(a) : kNone; };
  };
  row("l1_face", "L1 face (normalised)",
      vs_reference([](const Accumulator& a) { return a.face / a.frames; }));
  row("l1_body", "L1 body (normalised)",
      vs_reference([](const Accumulator& a) { return a.body / a.frames; }));
  row("l1_hands", "L1 hands (normalised)",
      vs_reference([](const Accumulator& a) { return a.hands / a.frames; }));
  row("l1_pose", "L1 body + hands (normalised)",
      vs_reference([](const Accumulator& a) { return a.pose / a.frames; }));
  row("face_mse_mm2", "face vertex MSE (mm^2)", vs_reference([](const Accumulator& a) {
        return a.face_vertices.vertex_frames ? 1e6 * a.face_vertices.mse() : kNone;
      }));
  row("face_lvd_mm", "face vertex velocity difference (mm/frame)",
      vs_reference([](const Accumulator& a) {
        return a.face_vertices.vertex_steps ? 1e3 * a.face_vertices.lvd() : kNone;
      }));
  row("joint_error_mm", "upper-body joint error (mm)",
      vs_reference([](const Accumulator& a) { return a.joint / a.frames; }));
  row("velocity_error_mm_s", "velocity error (mm/s)",
      vs_reference([](const Accumulator& a) { return a.velocity / a.frames; }));
  row("frechet_kinematic", "Frechet kinematic distance*", vs_reference([&](const Accumulator& a) {
        return a.frechet_rows.empty() || reference_rows.empty()
                   ? kNone
                   : frechet_distance(reference_rows, a.frechet_rows, F);
      }));
  row("l1div", "diversity: L1div of the joints (m)",
      [](const Accumulator& a) { return a.l1div / a.frames; });
  row("l1_variance", "diversity: L1 variance of the parameters",
      [](const Accumulator& a) { return a.variance / a.frames; });
  if (pairwise_frames > 0) {
    std::vector<double> values(table.columns.size(), kNone);
    values[0] = pairwise / double(pairwise_frames);
    table.rows.push_back(
        {"pairwise_l1", "diversity: pairwise L1 of the --motion sets", std::move(values)});
  }
  row("jitter_m_s2", "jitter (m/s^2)", [](const Accumulator& a) { return a.jitter / a.frames; });
  const bool unsmoothed = !acc[0].unsmoothed_seams.seam_change.empty();
  for (const bool raw : {false, true}) {
    if (raw && !unsmoothed) continue;
    auto seam = [raw](auto statistic) {
      return [raw, statistic](const Accumulator& a) {
        const SeamSamples& samples = raw ? a.unsmoothed_seams : a.seams;
        if (samples.seam_change.empty()) return kNone;
        return statistic(seam_continuity(samples));
      };
    };
    const std::string key = raw ? "_unsmoothed" : "", label = raw ? " without Eq. 2" : "";
    row("seam_change" + key, "seams: largest change in the joint" + label,
        seam([](const SeamContinuity& c) { return c.seam_change; }));
    row("seam_acceleration" + key, "seams: largest acceleration in the joint" + label,
        seam([](const SeamContinuity& c) { return c.seam_acceleration; }));
    row("seams_visible" + key, "seams beyond the within-window p99" + label,
        seam([](const SeamContinuity& c) { return double(c.visible) / c.seams; }));
  }
  auto stretches = [](auto statistic) {
    return [statistic](const Accumulator& a) {
      return a.seams.stretch_change.empty() ? kNone : statistic(seam_continuity(a.seams));
    };
  };
  row("within_change", "within windows: largest change in as many frames",
      stretches([](const SeamContinuity& c) { return c.within_change; }));
  row("within_acceleration", "within windows: largest acceleration in as many frames",
      stretches([](const SeamContinuity& c) { return c.within_acceleration; }));
  if (audio) {
    row("beat_consistency", "beat consistency: waveform onsets (EMAGE)",
        [](const Accumulator& a) { return a.onsets ? a.onset_bc / double(a.onsets) : kNone; });
    row("beat_consistency_stressed", "beat consistency: stressed onsets",
        [](const Accumulator& a) { return a.beats ? a.bc / double(a.beats) : kNone; });
    row("beat_hits", "stressed onsets with a stroke within 100 ms",
        [](const Accumulator& a) { return a.beats ? double(a.hits) / double(a.beats) : kNone; });
    row("jaw_loudness", "jaw-loudness correlation", [](const Accumulator& a) {
      return a.jaw.size() >= 2 ? pearson(a.jaw, a.loudness) : kNone;
    });
  }
}

// What the table's figures mean, for its reader.
std::vector<std::string> evaluation_notes(const EvaluationTable& table, bool from_checkpoint,
                                          size_t clips, bool captured, bool audio) {
  char kept[200];
  std::snprintf(kept, sizeof kept, "parameter space: %s (body PCA keeps %.4f%% of the variance)",
                from_checkpoint ? "the checkpoint's speaker model, fitted on its training clips"
                                : "a speaker model fitted on the reference clips",
                100 * table.variance_kept);
  std::vector<std::string> notes;
  notes.emplace_back(
      "* Frechet distance between Gaussians of upper-body joint positions and velocities over "
      "8-frame windows: no learned encoder, so not comparable with published FGD values");
  notes.emplace_back(kept);
  notes.emplace_back(
      "face vertex MSE / LVD: the vertices expressions and the jaw move, posed by them alone "
      "with the reference's shape; mean over frames and face vertices of the squared distance, "
      "and of the L1 norm of the difference of frame-to-frame velocities (EMAGE divides by 3 x "
      "all mesh vertices instead: multiply by face vertices / (3 x mesh vertices) to compare)");
  notes.emplace_back(
      "seams: recurrent inference windows of 128 frames every 127 (docs/design.md); a seam's joint "
      "is frames s-1 .. s+10 (what Eq. 2 moves), its largest per-frame change and acceleration "
      "(mean |.| over the normalised parameters) against every 12-frame stretch inside windows");
  notes.emplace_back(clips == 1
                         ? "other clip: only one clip, so its own motion shifted by half its length"
                         : "other clip: each clip's reference against the next clip's real "
                           "motion, tiled to length");
  if (captured)
    notes.push_back(
        "other clip, captured: the same with another clip's motion as the capture (fitting) gave "
        "it, which carries the capture's error as a model trained on captured motion does");
  if (audio)
    notes.push_back(
        "beat consistency (EMAGE): waveform onsets (spectral flux, peak picking; not within "
        "2 s of either end) against each spine and arm joint's speed minima of order 7 above "
        "0.1 of the reference's mean speed, sigma 0.3 s, averaged over joints; stressed: "
        "syllable onsets of audio/prosody.h (what the synthetic speaker's strokes follow) "
        "against stops of the mean upper-body speed (minima rising 0.05 m/s within 10 frames)");
  return notes;
}

}  // namespace

std::vector<EvaluationClip> read_evaluation_clips(const EvaluationPaths& paths) {
  std::vector<std::string> names;
  if (fs::is_directory(paths.reference)) {
    for (const auto& e : fs::directory_iterator(paths.reference))
      if (e.is_regular_file() && e.path().extension() == ".npz")
        names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    if (names.empty()) throw InputError(paths.reference.string() + ": no motion .npz files");
    for (const fs::path& m : paths.motions)
      if (!fs::is_directory(m))
        throw InputError(m.string() + ": must be a folder, as the reference " +
                         paths.reference.string() + " is");
    if (!paths.audio.empty() && !fs::is_directory(paths.audio))
      throw InputError(paths.audio.string() + ": must be a folder, as the reference is");
  } else {
    if (!fs::exists(paths.reference)) throw InputError(paths.reference.string() + ": no such file");
    names.push_back(paths.reference.stem().string());
  }
  if (paths.motions.empty()) throw InputError("evaluate needs at least one --motion");

  std::vector<EvaluationClip> clips;
  for (const std::string& name : names) {
    body::Motion reference = read_at_30(member(paths.reference, name, ".npz"), name);
    std::vector<body::Motion> generated;
    for (const fs::path& set : paths.motions) {
      const fs::path file = member(set, name, ".npz");
      if (!fs::exists(file))
        throw InputError("clip '" + name + "': " + file.string() + ": no such file");
      generated.push_back(read_at_30(file, name));
      require_length(name, file.string(), generated.back().frames, reference.frames);
    }
    const fs::path wav = paths.audio.empty() ? fs::path() : member(paths.audio, name, ".wav");
    clips.push_back(make_evaluation_clip(name, std::move(reference), std::move(generated), wav));
  }
  return clips;
}

EvaluationClip make_evaluation_clip(std::string name, body::Motion reference,
                                    std::vector<body::Motion> generated,
                                    const std::filesystem::path& audio,
                                    std::optional<body::Motion> unsmoothed) {
  EvaluationClip c;
  c.name = std::move(name);
  c.reference = reference.frame_rate == speaker::kFrameRate
                    ? std::move(reference)
                    : speaker::resample_motion(reference, speaker::kFrameRate);
  int frames = c.reference.frames;
  for (body::Motion& g : generated) {
    c.generated.push_back(g.frame_rate == speaker::kFrameRate
                              ? std::move(g)
                              : speaker::resample_motion(g, speaker::kFrameRate));
    require_length(c.name, "a generated motion", c.generated.back().frames, c.reference.frames);
    frames = std::min(frames, c.generated.back().frames);
  }
  if (unsmoothed) {
    c.unsmoothed = unsmoothed->frame_rate == speaker::kFrameRate
                       ? std::move(*unsmoothed)
                       : speaker::resample_motion(*unsmoothed, speaker::kFrameRate);
    require_length(c.name, "the unsmoothed motion", c.unsmoothed->frames, c.reference.frames);
    frames = std::min(frames, c.unsmoothed->frames);
  }
  if (!audio.empty()) {
    try {
      const audio::Audio a = audio::decode(audio);
      const std::vector<float> speech =
          audio::resample(a.samples, a.sample_rate, audio::kSpeechRate);
      const audio::Prosody p = audio::analyze_prosody(speech);
      c.onsets = audio::waveform_onsets(speech);
      c.duration = double(a.samples.size()) / a.sample_rate;
      const audio::Clock clock(speaker::kFrameRate, a.sample_rate, int64_t(a.samples.size()));
      require_length(c.name, audio.string(), int(clock.frames()), c.reference.frames);
      c.beats = audio::event_times(p.stressed);
      const std::vector<float> l = audio::on_clock(p.loudness, p.rate, clock);
      c.loudness.assign(l.begin(), l.end());
      frames = std::min(frames, int(l.size()));
    } catch (const InputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw InputError("clip '" + c.name + "': " + e.what());
    }
    c.has_audio = true;
    c.loudness.resize(size_t(frames));
  }
  trim(c.reference, frames);
  for (body::Motion& g : c.generated) trim(g, frames);
  if (c.unsmoothed) trim(*c.unsmoothed, frames);
  return c;
}

EvaluationTable evaluate(const std::vector<EvaluationClip>& clips, const body::Model& model,
                         const speaker::SpeakerModel* space) {
  if (clips.empty()) throw InputError("evaluate: no clips");
  std::vector<speaker::NamedMotion> references;
  references.reserve(clips.size());
  for (const EvaluationClip& c : clips) references.push_back({c.name, &c.reference});
  const speaker::SpeakerModel s =
      space ? *space : speaker::fit_motion_model(references, model, speaker::Posture::Auto);

  EvaluationTable table;
  const bool captured = bool(clips.front().captured_other);
  table.columns = {"generated", "reference", "mean pose", "other clip"};
  if (captured) table.columns.push_back("other clip, captured");
  table.clips = int(clips.size());
  table.variance_kept = s.body.variance_kept();
  Evaluation e{.model = model,
               .s = s,
               .subset = body::joint_subset(model),
               .audio = clips.front().has_audio,
               .captured = captured,
               .acc = std::vector<Accumulator>(table.columns.size())};
  e.acc[1].applies_to_reference = false;

  // The reference's joints first: every column's joint beats are found on speeds normalised
  // by the reference's mean speed per joint (EMAGE's "dataset mean").
  std::vector<JointTrack> ref_tracks;
  SpeedSums reference_speed;
  for (const EvaluationClip& c : clips) {
    ref_tracks.push_back(joint_track(model, e.subset, c.reference, upper_body_joints()));
    reference_speed.add(joint_speed_sums(select_joints(ref_tracks.back(), beat_joints())));
  }
  e.mean_speed = reference_speed.means();
  for (size_t i = 0; i < clips.size(); ++i)
    e.add(clips[i], clips[(i + 1) % clips.size()], ref_tracks[i]);
  table.frames = e.frames;
  e.add_rows(table);
  table.notes = evaluation_notes(table, space != nullptr, clips.size(), captured, e.audio);
  return table;
}

std::string EvaluationTable::text() const {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "evaluate: %d clips, %lld frames at 30 fps\n", clips, frames);
  out += line;
  std::snprintf(line, sizeof line, "%-44s", "metric");
  out += line;
  for (const std::string& c : columns) {
    std::snprintf(line, sizeof line, " %11s", c.c_str());
    out += line;
  }
  out += "\n";
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "%-44s", r.label.c_str());
    out += line;
    for (double v : r.values) {
      if (std::isnan(v))
        std::snprintf(line, sizeof line, " %11s", "-");
      else
        std::snprintf(line, sizeof line, " %11.4g", v);
      out += line;
    }
    out += "\n";
  }
  for (const std::string& n : notes) out += n + "\n";
  return out;
}

std::string EvaluationTable::json() const {
  nlohmann::json j;
  j["clips"] = clips;
  j["frames"] = frames;
  j["body_variance_kept"] = variance_kept;
  j["columns"] = columns;
  j["notes"] = notes;
  for (const Row& r : rows) {
    nlohmann::json values;
    for (size_t k = 0; k < columns.size(); ++k)
      values[columns[k]] = std::isnan(r.values[k]) ? nlohmann::json() : nlohmann::json(r.values[k]);
    j["metrics"][r.key] = values;
  }
  return j.dump(2);
}

}  // namespace vkg::metrics
