#include "pipeline/demo_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace vkg::pipeline {
namespace {

std::string number(double v, const char* pattern = "%.4g") {
  if (std::isnan(v)) return "–";
  char text[64];
  std::snprintf(text, sizeof text, pattern, v);
  return text;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A table as header + rows of cells, rendered in either format.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  // A '|' inside a cell would end it early.
  static std::string cell(const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '|') out.push_back('\\');
      out.push_back(c);
    }
    return out;
  }
  std::string markdown() const {
    std::string out = "|";
    for (const auto& h : header) out += " " + h + " |";
    out += "\n|";
    for (size_t i = 0; i < header.size(); ++i) out += i ? "---:|" : "---|";
    out += "\n";
    for (const auto& r : rows) {
      out += "|";
      for (const auto& c : r) out.append(" ").append(cell(c)).append(" |");
      out += "\n";
    }
    return out + "\n";
  }
  std::string html() const {
    std::string out = "<table><tr>";
    for (const auto& h : header) out += "<th>" + escape(h) + "</th>";
    out += "</tr>\n";
    for (const auto& r : rows) {
      out += "<tr>";
      for (const auto& c : r) out += "<td>" + escape(c) + "</td>";
      out += "</tr>\n";
    }
    return out + "</table>\n";
  }
};

Table fitting_table(const FitAccuracy& f) {
  return {{"measure", "value"},
          {{"frames fitted (training clips)", std::to_string(f.frames)},
           {"reprojection to the noisy keypoints, median of per-frame medians (px)",
            number(f.median_px, "%.2f")},
           {"body joints against the ground truth, camera coordinates (mm)",
            number(f.joint_mm, "%.1f")},
           {"the same after aligning each frame (Procrustes: rotation, translation, scale; mm)",
            number(f.aligned_mm, "%.1f")},
           {"fitting time per frame, CPU (ms)", number(f.ms_per_frame, "%.1f")}}};
}

Table evaluation_table(const metrics::EvaluationTable& t) {
  Table out;
  out.header.push_back("metric");
  for (const auto& c : t.columns) out.header.push_back(c);
  for (const auto& r : t.rows) {
    std::vector<std::string> row{r.label};
    for (double v : r.values) row.push_back(number(v));
    out.rows.push_back(row);
  }
  return out;
}

Table stage_table(const DemoResult& r) {
  Table out{{"stage", "seconds", "what"}, {}};
  for (const auto& s : r.stages) out.rows.push_back({s.stage, number(s.seconds, "%.1f"), s.detail});
  out.rows.push_back({"total", number(r.total_seconds, "%.1f"), ""});
  return out;
}

Table curve_table(const DemoResult& r) {
  Table out{{"step", "training L1", "validation L1"}, {}};
  for (const auto& p : r.curve)
    if (p.validation_l1 >= 0)
      out.rows.push_back({std::to_string(p.step), number(p.train_l1), number(p.validation_l1)});
  out.rows.push_back({"mean pose", "", number(r.mean_pose_validation_l1)});
  out.rows.push_back({"another clip's motion", "", number(r.other_clip_validation_l1)});
  return out;
}

std::string sentences(const DemoResult& r, bool html) {
  std::string out;
  for (const auto& clip : r.held_out)
    for (const auto& s : clip.sentences)
      out += html ? "<li>" + escape(clip.name) + ": " + escape(s) + "</li>\n"
                  : "- " + clip.name + ": " + s + "\n";
  return out;
}

constexpr const char* kGenerated =
    "Every video and picture here is synthetic: rendered from generated (or synthetic ground "
    "truth) motion, marked \"generated\" in the picture and in the MP4's comment and "
    "description tags.";

constexpr const char* kAgainstFitted =
    "Against the held-out clips' fitted motion (the paper's protocol: its test motion is fitted "
    "from video as its training motion is; the model learnt fitted motion).";
constexpr const char* kVerdict =
    "The held-out clips against their synthetic ground truth (the second table): lively = L1div "
    "at least 0.7 of the truth's; in sync = beat consistency on waveform onsets above another "
    "clip's real motion and at least 0.9 of the truth's; accurate = L1 on body and hands below "
    "another clip's captured (fitted) motion (the generated motion learnt fitted motion, so it "
    "carries the fit's error, which another clip's truth does not); face = face vertex MSE below "
    "the mean pose's (the L1 over expression coefficients, shown beside it, weighs the idle ones "
    "no speech predicts as much as the loudness-driven ones) and jaw-loudness at least 0.7; smooth "
    "= jitter at most 1.5 times the truth's and no seam beyond the within-window "
    "99th percentile.";
constexpr const char* kAgainstTruth =
    "Against the synthetic ground truth of the same clips. Global orientation and translation "
    "carry the fit's depth ambiguity, and the parameter space is the checkpoint's (normalised by "
    "the fitted training clips), so the fit's offsets in nearly constant channels weigh heavily "
    "in the L1 rows; the column \"other clip, captured\" carries the same offsets.";

}  // namespace

std::string verdict_line(const DemoResult& r) {
  return "verdict against the ground truth: " + metrics::verdict_summary(r.verdict);
}

std::string report_markdown(const DemoSettings& s, const DemoResult& r) {
  std::ostringstream md;
  md << "# vkgesture demo\n\n" << kGenerated << "\n\n";
  md << "Open `index.html` for the videos side by side. The pipeline: procedural body, synthetic "
        "speaker (espeak-ng speech and its ground-truth motion), synthetic OpenPose keypoints "
        "with noise, dropouts and glitches, video fitting, training on the fitted motion, "
        "generation for held-out speech the model never saw.\n\n";
  md << "## Settings\n\n```\n" << s.describe() << "```\n\n";
  md << "## Files\n\n"
        "- `speech.mp4`: the generated speaker on the first held-out clip, with its speech\n"
        "- `side-by-side.mp4`: generated (left) | ground truth (right), the same held-out "
        "audio\n"
        "- `contact-sheet.png`, `trace.png`: the generated motion; `trace-truth.png`: the "
        "ground truth's\n"
        "- `loss.png`, `loss.csv`: the training curve\n"
        "- `model.safetensors`, `body.npz`: the trained checkpoint and the body (`vkgesture "
        "speak --weights model.safetensors --model body.npz --text \"...\" --out my.mp4`)\n"
        "- `data/`: speaker, held-out clips, keypoints, fitted and generated motion\n\n";
  md << "## Held-out sentences\n\n" << sentences(r, false) << "\n";
  md << "## Fitting accuracy (training clips, against the ground truth)\n\n"
     << fitting_table(r.fit).markdown();
  md << "## Training (on the fitted motion)\n\n![training curve](loss.png)\n\n"
     << curve_table(r).markdown();
  md << "## Evaluation on the held-out clips\n\n"
     << kAgainstFitted << "\n\n"
     << evaluation_table(r.evaluation).markdown();
  md << kAgainstTruth << "\n\n" << evaluation_table(r.evaluation_truth).markdown();
  for (const auto& n : r.evaluation.notes) md << "- " << n << "\n";
  md << "\n## Verdict\n\n" << kVerdict << "\n\n**" << verdict_line(r) << "**\n\n";
  for (const auto& line : r.verdict) md << "- " << line.text() << "\n";
  md << "\n";
  md << "## Time of every stage\n\n" << stage_table(r).markdown();
  return md.str();
}

std::string index_html(const DemoSettings& s, const DemoResult& r) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       "<title>vkgesture demo</title>\n<style>\n"
       "body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}\n"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px "
       "8px;text-align:right}td:first-child,th:first-child{text-align:left}\n"
       ".row{display:flex;gap:16px;flex-wrap:wrap;align-items:flex-start}"
       "video,img{max-width:100%}figure{margin:0}\n"
       "pre{background:#f4f4f4;padding:8px;overflow-x:auto}\n</style></head><body>\n";
  h << "<h1>vkgesture demo</h1>\n<p>" << escape(kGenerated) << "</p>\n";
  h << "<div class=\"row\"><figure><video controls src=\"speech.mp4\" width=\"480\"></video>"
       "<figcaption>speech.mp4: generated, held-out speech</figcaption></figure>\n"
       "<figure><video controls src=\"side-by-side.mp4\" width=\"640\"></video>"
       "<figcaption>side-by-side.mp4: generated | ground truth</figcaption></figure></div>\n";
  h << "<h2>Held-out sentences</h2><ul>" << sentences(r, true) << "</ul>\n";
  h << "<h2>Pictures</h2><div class=\"row\">"
       "<figure><img src=\"contact-sheet.png\" width=\"480\"><figcaption>contact sheet "
       "(generated)</figcaption></figure>"
       "<figure><img src=\"trace.png\" width=\"340\"><figcaption>trace (generated)</figcaption>"
       "</figure><figure><img src=\"trace-truth.png\" width=\"340\"><figcaption>trace (ground "
       "truth)</figcaption></figure></div>\n";
  h << "<h2>Fitting accuracy</h2>" << fitting_table(r.fit).html();
  h << "<h2>Training</h2><img src=\"loss.png\" width=\"640\">" << curve_table(r).html();
  h << "<h2>Evaluation on the held-out clips</h2><p>" << escape(kAgainstFitted) << "</p>"
    << evaluation_table(r.evaluation).html() << "<p>" << escape(kAgainstTruth) << "</p>"
    << evaluation_table(r.evaluation_truth).html() << "<ul>";
  for (const auto& n : r.evaluation.notes) h << "<li>" << escape(n) << "</li>";
  h << "</ul><h2>Verdict</h2><p>" << escape(kVerdict) << "</p><p><b>" << escape(verdict_line(r))
    << "</b></p><ul>";
  for (const auto& line : r.verdict) h << "<li>" << escape(line.text()) << "</li>";
  h << "</ul>\n";
  h << "<h2>Time of every stage</h2>" << stage_table(r).html();
  h << "<h2>Settings</h2><pre>" << escape(s.describe()) << "</pre>\n</body></html>\n";
  return h.str();
}

}  // namespace vkg::pipeline
