#pragma once
// What a user wants of generated gestures, as pass/fail lines over an evaluation table
// (evaluation.h) whose reference is the truth for the same speech:
//   lively    L1div of the joints at least kLively of the truth's;
//   in sync   beat consistency (waveform onsets) above another clip's real motion and at
//             least kInSync of the truth's;
//   accurate  L1 on body + hands below another clip's real motion on the same audio (its
//             captured motion where the table has that column: a model trained on captured
//             motion carries the capture's error, which another clip's truth does not);
//   face      face vertex MSE below the mean pose's, and jaw-loudness correlation at least
//             kJaw. Not the L1 over normalised expression coefficients (shown beside it): that
//             gives every coefficient the same weight however little it moves the face, and a
//             speaker's idle expressions, which no speech predicts, then outweigh the ones the
//             speech drives;
//   smooth    jitter at most kJitter of the truth's, and no seam beyond the within-window
//             99th percentile (seam continuity, metrics.h).
// Each alone can be gamed (a jittery motion has many beats, a still one no jitter), so the
// lines are read together. A row the table lacks (no audio, no seams) fails its line and
// says so.
#include <string>
#include <vector>

#include "metrics/evaluation.h"

namespace vkg::metrics {

inline constexpr double kLively = 0.7, kInSync = 0.9, kJaw = 0.7, kJitter = 1.5;

struct VerdictLine {
  std::string axis;    // lively, in sync, accurate, face, smooth
  std::string detail;  // the numbers and the targets
  bool pass = false;
  std::string text() const { return axis + ": " + (pass ? "pass" : "FAIL") + " (" + detail + ")"; }
};

std::vector<VerdictLine> verdict(const EvaluationTable& table);
// "4 of 5 pass: lively, in sync, ..." in one line.
std::string verdict_summary(const std::vector<VerdictLine>& lines);

}  // namespace vkg::metrics
