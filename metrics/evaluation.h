#pragma once
// `vkgesture evaluate`: generated motion against reference motion of the same clips, in one
// table of metrics (metrics.h) with the baselines every claim needs beside it, computed on the
// same clips:
//   reference   the real motion itself (its own beats, jitter, jaw-loudness correlation);
//   mean pose   the reference's mean parameter vector held still;
//   other clip  real motion of another clip of the same speaker: each clip against the next
//               clip's reference (in name order, tiled to length), or the clip itself shifted
//               by half its length when there is only one: realistic but unsynchronised;
//   other clip, captured   (when the clips have captured_other) the same with another clip's
//               captured motion, tiled or shifted alike.
// A generated motion is only good when it beats both baselines on the synchrony rows.
//
// The parameter space (for L1, diversity and seams) is a speaker model fitted on the reference
// clips (dataset.h fit_motion_model), so values are in normalised units of the reference, or
// the one a checkpoint was trained in (evaluate --weights), so L1 is the trainer's.
// Beats, two ways: as BEAT/EMAGE compute beat consistency, the waveform's onsets
// (audio/onsets.h, spectral flux with peak picking; the first and last 2 s left out) against
// each arm and spine joint's own beats (metrics.h joint beats, speeds normalised by the
// reference's); and the stressed syllable onsets of audio/prosody.h against the mean
// upper-body speed's stops (the synthetic speaker places its strokes on those onsets, so that
// row is circular for it). The jaw correlates with the prosody loudness on the video clock.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "body/model.h"
#include "body/motion.h"
#include "speaker/speaker_model.h"

namespace vkg::metrics {

struct EvaluationPaths {
  std::filesystem::path reference;             // a motion .npz or a folder of them
  std::vector<std::filesystem::path> motions;  // each a file or a folder with the same names
  std::filesystem::path audio;                 // optional: a .wav or a folder of NAME.wav
};

struct EvaluationClip {
  std::string name;
  body::Motion reference;               // 30 fps
  std::vector<body::Motion> generated;  // one per motion set, trimmed to the reference
  // The first generated motion without seed Eq. 2's smoothing, when the caller has it: the
  // table then has the seam jump both ways.
  std::optional<body::Motion> unsmoothed;
  // Scoring a model trained on captured (fitted) motion against the truth: another clip's
  // motion as the capture gave it (30 fps, the reference's expression count; the demo gives
  // the next clip's fitted motion, with one clip the clip's own), for the "other clip,
  // captured" column. It carries the capture's error as the generated motion does, which the
  // truth of another clip does not. All clips or none.
  std::optional<body::Motion> captured_other;
  bool has_audio = false;
  double duration = 0;           // of the speech, seconds
  std::vector<double> onsets;    // waveform onsets, seconds
  std::vector<double> beats;     // stressed syllable onsets, seconds
  std::vector<double> loudness;  // per frame, [0, 1]
};

// Reads and validates every clip (frame rates other than 30 resampled; lengths must agree
// within 2 frames and are trimmed to the shortest); errors are vkg::InputError naming the clip.
std::vector<EvaluationClip> read_evaluation_clips(const EvaluationPaths& paths);

// One clip from motions in memory (any frame rate: resampled to 30 fps) and, when `audio` is
// not empty, its speech for the beat and jaw rows; lengths checked and trimmed as
// read_evaluation_clips does.
EvaluationClip make_evaluation_clip(std::string name, body::Motion reference,
                                    std::vector<body::Motion> generated,
                                    const std::filesystem::path& audio,
                                    std::optional<body::Motion> unsmoothed = std::nullopt);

struct EvaluationTable {
  struct Row {
    std::string key;             // for --json
    std::string label;           // for the table, with the unit
    std::vector<double> values;  // per column; NaN where it does not apply
  };
  std::vector<std::string> columns;
  std::vector<Row> rows;
  std::vector<std::string> notes;
  int clips = 0;
  long long frames = 0;
  double variance_kept = 0;

  std::string text() const;
  std::string json() const;
};

// `space`: the speaker model whose normalised parameters the L1, diversity and seam rows are
// in; by default one fitted on the clips' reference motion.
EvaluationTable evaluate(const std::vector<EvaluationClip>& clips, const body::Model& model,
                         const speaker::SpeakerModel* space = nullptr);

}  // namespace vkg::metrics
