// vkgesture fit: the modified SMPLify-X of fitting/fitter.h over a folder of OpenPose JSON,
// written as a motion file whose joints project through the camera onto the keypoints;
// --keypoints-list fits many such folders, spread over mpirun's ranks.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "body/beat2_motion.h"
#include "body/model.h"
#include "body/motion.h"
#include "fitting/fit_folder.h"
#include "io/atomic_file.h"
#include "io/error.h"
#include "io/outputs.h"
#include "io/path_list.h"
#include "parallel/communicator.h"
#include "tools/clip_list.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct FitOptions {
  std::string model, keypoints, out, report, keypoints_list;
  fitting::FolderFitOptions fit;
  bool no_temporal = false;
  std::string posture = "standing";
  std::string layout = "ours";
};

void write_report(io::AtomicFile& file, const std::vector<fitting::KeypointFrame>& frames,
                  const std::vector<fitting::FrameFit>& fits) {
  std::ostringstream csv;
  csv << "frame,file_number,fitted,points,median_px,mean_px,max_px,left_foot_planted,"
         "right_foot_planted,ms\n";
  for (size_t t = 0; t < fits.size(); ++t) {
    const auto& f = fits[t];
    csv << t << ',' << frames[t].number << ',' << f.fitted << ',' << f.reprojection.points << ','
        << f.reprojection.median << ',' << f.reprojection.mean << ',' << f.reprojection.max << ','
        << f.planted[0] << ',' << f.planted[1] << ',' << 1e3 * f.seconds << '\n';
  }
  const std::string text = csv.str();
  io::write_to(file, [&text](std::ostream& out) { out << text; });
}

// The per-frame median reprojection errors of a clip's fits, summarised.
struct Reprojections {
  double median = 0, p95 = 0, worst = 0;
  size_t worst_frame = 0;
  int unfitted = 0;  // frames with too few torso keypoints to place the camera
};

Reprojections summarize(const std::vector<fitting::FrameFit>& fits) {
  Reprojections r;
  std::vector<double> sorted;
  for (size_t t = 0; t < fits.size(); ++t) {
    sorted.push_back(fits[t].reprojection.median);
    if (fits[t].reprojection.median > fits[r.worst_frame].reprojection.median) r.worst_frame = t;
    r.unfitted += !fits[t].fitted;
  }
  std::sort(sorted.begin(), sorted.end());
  r.median = sorted[sorted.size() / 2];
  r.p95 = sorted[std::min(sorted.size() - 1, size_t(0.95 * double(sorted.size())))];
  r.worst = fits[r.worst_frame].reprojection.median;
  return r;
}

// What one clip reads and writes; `out_option`, `report_option` name the outputs in messages.
struct FitClip {
  std::vector<std::filesystem::path> inputs;  // the model (and the list), then the keypoints
  std::string keypoints, out, report;
  std::string out_option = "--out", report_option = "--report";
};

// One clip fitted, its motion (and report) written together or not at all.
fitting::FolderFit fit_clip(const body::Model& model, const FitClip& clip,
                            const fitting::FolderFitOptions& fit, body::MotionLayout layout) {
  io::Outputs outputs(clip.inputs);
  io::AtomicFile& motion_file = outputs.add(clip.out, clip.out_option);
  io::AtomicFile* report_file =
      clip.report.empty() ? nullptr : &outputs.add(clip.report, clip.report_option);
  fitting::FolderFit result = fitting::fit_keypoint_folder(model, clip.keypoints, fit);
  body::write_motion_in(layout, motion_file.temp_path(), result.motion, model.hand_mean,
                        clip.out_option + " " + clip.out);
  if (report_file) write_report(*report_file, result.frames, result.fits);
  outputs.commit();
  return result;
}

void fit_one(FitOptions& o) {
  const fitting::FitOptions& fit = o.fit.fit;
  if (o.keypoints.empty() || o.out.empty())
    throw InputError("fit: give --keypoints DIR and --out MOTION.npz, or --keypoints-list LIST");
  const body::Model model = body::load_model(o.model);
  if (isatty(fileno(stderr)))
    o.fit.on_frame = [](size_t done, size_t total, const fitting::FrameFit& f) {
      std::fprintf(stderr, "\rfitting frame %zu/%zu, %.1f px median%s", done, total,
                   f.reprojection.median, done == total ? "\n" : "");
    };
  const fitting::FolderFit result =
      fit_clip(model, {{o.model, o.keypoints}, o.keypoints, o.out, o.report}, o.fit,
               body::parse_motion_layout(o.layout, "--layout"));
  const auto& frames = result.frames;
  const auto& fits = result.fits;
  const Reprojections r = summarize(fits);
  std::printf(
      "per-frame median reprojection: median %.2f px, 95th percentile %.2f px, worst %.2f "
      "px (frame %zu, %s)\n",
      r.median, r.p95, r.worst, r.worst_frame, frames[r.worst_frame].file.filename().c_str());
  if (r.unfitted)
    std::printf("%d frames had too few torso keypoints to place the camera\n", r.unfitted);
  std::printf(
      "fitted %zu frames (%s%s%s) in %.2f s (first %.0f ms, then %.1f ms/frame) -> %s%s%s\n",
      fits.size(), fit.temporal ? "temporal" : "--no-temporal", fit.feet ? ", foot contact" : "",
      fit.posture == fitting::Posture::Seated ? ", seated" : "", result.seconds,
      1e3 * fits[0].seconds,
      fits.size() > 1 ? 1e3 * (result.seconds - fits[0].seconds) / double(fits.size() - 1) : 0.0,
      o.out.c_str(), o.report.empty() ? "" : ", ", o.report.c_str());
}

// --keypoints-list: every line's folder fitted with the same options, the clips spread over
// mpirun's ranks (tools/clip_list.h).
void fit_list(const FitOptions& o) {
  parallel::Communicator& ranks = parallel::world();
  run_clip_list(ranks, "fitted", [&o] {
    const std::vector<io::PathListLine> lines =
        io::read_path_list(o.keypoints_list, 2, 3, "KEYPOINT_DIR OUT.npz [REPORT.csv]");
    // Every output against every input and every other output before any clip starts.
    std::vector<std::filesystem::path> inputs{o.model, o.keypoints_list};
    for (const io::PathListLine& line : lines) {
      if (!std::filesystem::is_directory(line.paths[0]))
        throw InputError(line.where + ": " + line.paths[0].string() +
                         ": not a folder (of OpenPose *_keypoints.json)");
      inputs.push_back(line.paths[0]);
    }
    io::Outputs outputs(inputs);
    for (const io::PathListLine& line : lines)
      for (size_t k = 1; k < line.paths.size(); ++k) outputs.add(line.paths[k], line.where);
    auto model = std::make_shared<const body::Model>(body::load_model(o.model));
    ClipList list;
    for (const io::PathListLine& line : lines)
      list.names.push_back(line.where + " " + line.paths[0].string() + " -> " +
                           line.paths[1].string());
    list.run = [&o, lines, model](size_t i) {
      const std::vector<std::filesystem::path>& paths = lines[i].paths;
      const FitClip clip{{o.model, o.keypoints_list, paths[0]},
                         paths[0],
                         paths[1],
                         paths.size() > 2 ? paths[2].string() : std::string(),
                         lines[i].where,
                         lines[i].where};
      const fitting::FolderFit result =
          fit_clip(*model, clip, o.fit, body::parse_motion_layout(o.layout, "--layout"));
      const Reprojections r = summarize(result.fits);
      char text[240];
      std::snprintf(text, sizeof text,
                    "%zu frames in %.2f s, per-frame median reprojection %.2f px (95th "
                    "percentile %.2f px, worst %.2f px at frame %zu)",
                    result.fits.size(), result.seconds, r.median, r.p95, r.worst, r.worst_frame);
      std::string line = text;
      if (r.unfitted)
        line += "; " + std::to_string(r.unfitted) +
                " frames had too few torso keypoints to place the camera";
      return line;
    };
    return list;
  });
}

void run_fit(FitOptions o) {
  fitting::FitOptions& fit = o.fit.fit;
  fit.temporal = !o.no_temporal;
  const fitting::MotionSmoothing& smoothing = o.fit.smoothing;
  if (smoothing.window != 0 && smoothing.order >= smoothing.window)
    throw InputError("--smooth-order " + std::to_string(smoothing.order) +
                     " must be below the --smooth window " + std::to_string(smoothing.window));
  fit.posture = o.posture == "seated" ? fitting::Posture::Seated : fitting::Posture::Standing;
  if (o.keypoints_list.empty())
    fit_one(o);
  else
    fit_list(o);
}

}  // namespace

void add_fit(CLI::App& app) {
  auto* cmd = app.add_subcommand("fit", "Fit SMPL-X to a video's OpenPose keypoints");
  auto o = std::make_shared<FitOptions>();
  cmd->add_option("--model", o->model, "SMPL-X-layout body model .npz")->required();
  auto* keypoints =
      cmd->add_option("--keypoints", o->keypoints, "Folder of OpenPose *_keypoints.json");
  auto* out = cmd->add_option("--out", o->out, "Motion .npz (trans in camera coordinates)");
  auto* report = cmd->add_option(
      "--report", o->report,
      "Per-frame reprojection statistics of the per-frame fits (before --smooth), .csv");
  cmd->add_option("--keypoints-list", o->keypoints_list,
                  "Text file of clips, one 'KEYPOINT_DIR OUT.npz [REPORT.csv]' a line, fitted "
                  "one by one (spread over the ranks under mpirun) instead of --keypoints")
      ->excludes(keypoints)
      ->excludes(out)
      ->excludes(report);
  cmd->add_option("--layout", o->layout,
                  "Motion file layout: ours (docs/formats.md) or beat2 (BEAT2's smplxflame_30 "
                  "files: y-up, relative hands, 300 betas, 100 expressions)")
      ->check(CLI::IsMember({"ours", "beat2"}))
      ->capture_default_str();
  cmd->add_option("--width", o->fit.fit.camera.width, "Image width, pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--height", o->fit.fit.camera.height, "Image height, pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--focal", o->fit.fit.camera.focal, "Focal length, pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--person", o->fit.person,
                  "Start the track at people[N] of the first frame with people "
                  "(default: the largest, most confident)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-temporal", o->no_temporal,
                "Plain per-frame SMPLify-X: every frame from scratch, no motion terms");
  cmd->add_flag("--feet,!--no-feet", o->fit.fit.feet,
                "Foot contact: hold toe and heel joints where their keypoints are still (default "
                "on; a no-op where the feet are not seen)");
  cmd->add_option("--posture", o->posture,
                  "standing | seated: the legs' prior, which holds where the keypoints do not "
                  "show the legs")
      ->check(CLI::IsMember({"standing", "seated"}))
      ->capture_default_str();
  cmd->add_option("--frame-rate", o->fit.frame_rate, "Frames per second of the video")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--smooth", o->fit.smoothing.window,
                  "Savitzky-Golay window (odd frames) over the fitted motion, which takes out "
                  "the keypoints' frame-to-frame noise; 0: none")
      ->check([](const std::string& text) {
        int w = -1;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), w);
        const bool whole = error == std::errc() && end == text.data() + text.size();
        return whole && (w == 0 || (w >= 5 && w % 2 == 1))
                   ? std::string()
                   : "--smooth " + text + ": expected an odd window of 5 or more, or 0";
      })
      ->capture_default_str();
  cmd->add_option("--smooth-order", o->fit.smoothing.order,
                  "Its polynomial degree (below the window)")
      ->check(CLI::Range(1, 7))
      ->capture_default_str();
  cmd->callback([o] { run_fit(*o); });
}

}  // namespace vkg::cli
