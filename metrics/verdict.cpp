#include "metrics/verdict.h"

#include <cmath>
#include <cstdio>
#include <optional>

namespace vkg::metrics {
namespace {

constexpr size_t kGenerated = 0, kReference = 1, kMeanPose = 2, kOtherClip = 3;

// The column "other clip, captured" where the table has it, else "other clip".
size_t captured_other(const EvaluationTable& t) {
  for (size_t k = 0; k < t.columns.size(); ++k)
    if (t.columns[k] == "other clip, captured") return k;
  return kOtherClip;
}

std::optional<double> value(const EvaluationTable& t, const std::string& key, size_t column) {
  for (const EvaluationTable::Row& r : t.rows)
    if (r.key == key && column < r.values.size() && std::isfinite(r.values[column]))
      return r.values[column];
  return std::nullopt;
}

std::string format(const char* pattern, double a, double b = 0, double c = 0, double d = 0) {
  char line[256];
  std::snprintf(line, sizeof line, pattern, a, b, c, d);
  return line;
}

VerdictLine missing(const std::string& axis, const std::string& what) {
  return {axis, "no " + what + " in the table", false};
}

}  // namespace

std::vector<VerdictLine> verdict(const EvaluationTable& t) {
  std::vector<VerdictLine> lines;
  {
    const auto g = value(t, "l1div", kGenerated), r = value(t, "l1div", kReference);
    if (!g || !r || *r <= 0)
      lines.push_back(missing("lively", "L1div"));
    else
      lines.push_back({"lively",
                       format("L1div %.4g m = %.2f x the truth's %.4g; target >= %.2f", *g, *g / *r,
                              *r, kLively),
                       *g >= kLively * *r});
  }
  {
    const auto g = value(t, "beat_consistency", kGenerated);
    const auto r = value(t, "beat_consistency", kReference);
    const auto o = value(t, "beat_consistency", kOtherClip);
    if (!g || !r || !o)
      lines.push_back(missing("in sync", "waveform-onset beat consistency"));
    else
      lines.push_back({"in sync",
                       format("beat consistency %.3f; another clip's motion %.3f; %.2f x the "
                              "truth's %.3f",
                              *g, *o, *g / *r, *r) +
                           format(", target >= %.2f", kInSync),
                       *g > *o && *g >= kInSync * *r});
  }
  {
    const size_t other = captured_other(t);
    const auto g = value(t, "l1_pose", kGenerated), o = value(t, "l1_pose", other);
    if (!g || !o)
      lines.push_back(missing("accurate", "L1 body + hands"));
    else
      lines.push_back(
          {"accurate",
           format(other == kOtherClip ? "L1 body + hands %.4f; another clip's motion %.4f"
                                      : "L1 body + hands %.4f; another clip's captured motion %.4f",
                  *g, *o),
           *g < *o});
  }
  {
    const auto g = value(t, "face_mse_mm2", kGenerated), m = value(t, "face_mse_mm2", kMeanPose);
    const auto l1 = value(t, "l1_face", kGenerated), l1_mean = value(t, "l1_face", kMeanPose);
    const auto jaw = value(t, "jaw_loudness", kGenerated);
    if (!g || !m || !jaw)
      lines.push_back(missing("face", "face vertex MSE or jaw-loudness correlation"));
    else
      lines.push_back({"face",
                       format("face vertex MSE %.3g mm^2; mean pose %.3g; jaw-loudness %.3f, "
                              "target >= %.2f",
                              *g, *m, *jaw, kJaw) +
                           (l1 && l1_mean ? format("; L1 face %.4f, mean pose %.4f", *l1, *l1_mean)
                                          : std::string()),
                       *g < *m && *jaw >= kJaw});
  }
  {
    const auto g = value(t, "jitter_m_s2", kGenerated), r = value(t, "jitter_m_s2", kReference);
    const auto seams = value(t, "seams_visible", kGenerated);
    if (!g || !r || *r <= 0)
      lines.push_back(missing("smooth", "jitter"));
    else {
      std::string detail = format("jitter %.3g m/s^2 = %.2f x the truth's %.3g, target <= %.2f", *g,
                                  *g / *r, *r, kJitter);
      detail += seams ? format("; seams beyond the within-window p99: %.0f %%", 100 * *seams)
                      : std::string("; no seams (a single window)");
      lines.push_back({"smooth", detail, *g <= kJitter * *r && (!seams || *seams == 0)});
    }
  }
  return lines;
}

std::string verdict_summary(const std::vector<VerdictLine>& lines) {
  int passed = 0;
  std::string failed;
  for (const VerdictLine& l : lines) {
    if (l.pass) {
      ++passed;
    } else {
      failed += (failed.empty() ? "" : ", ") + l.axis;
    }
  }
  return std::to_string(passed) + " of " + std::to_string(lines.size()) + " pass" +
         (failed.empty() ? "" : "; failing: " + failed);
}

}  // namespace vkg::metrics
