#include "pipeline/demo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include <Eigen/Dense>

#include "body/lbs_joints.h"
#include "body/motion.h"
#include "body/procedural.h"
#include "fitting/fitter.h"
#include "fitting/openpose.h"
#include "fitting/smooth_motion.h"
#include "io/atomic_file.h"
#include "io/atomic_folder.h"
#include "io/error.h"
#include "nn/gesture_model.h"
#include "pipeline/demo_report.h"
#include "pipeline/side_by_side.h"
#include "pipeline/speech_video.h"
#include "render/chart.h"
#include "render/pictures.h"
#include "render/sheets.h"
#include "speaker/dataset.h"
#include "speaker/evaluation.h"
#include "speaker/synthetic.h"

namespace vkg::pipeline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// SMPL-X's body joints (pelvis to wrists): what the fitting accuracy is measured on.
constexpr int kBodyJoints = 22;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

template <typename... Args>
std::string format(const char* pattern, Args... args) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, pattern, args...);
  return buffer;
}

// The folders of one demo run.
struct Layout {
  fs::path out, data, speaker, held_out, keypoints, fitted, held_out_fitted, generated;
  explicit Layout(const fs::path& o)
      : out(o),
        data(o / "data"),
        speaker(data / "speaker"),
        held_out(data / "held-out"),
        keypoints(data / "keypoints"),
        fitted(data / "fitted"),
        held_out_fitted(data / "held-out-fitted"),
        generated(data / "generated") {}
};

// One training clip through the paper's video path: keypoints written as OpenPose JSON,
// read back, tracked and fitted; the fitted motion is compared with the truth.
struct ClipFit {
  std::string name;
  std::vector<double> medians;
  double joint_sum = 0, aligned_sum = 0, seconds = 0;
  long long joints = 0;
};

// `points` moved onto `target` by the similarity (rotation, translation, scale) that fits
// best in the least-squares sense (Umeyama): the fit's 3D error without the camera's
// depth-scale ambiguity (a smaller body nearer the camera projects the same).
Eigen::Matrix3Xd procrustes(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& target) {
  const Eigen::Vector3d a = points.rowwise().mean(), b = target.rowwise().mean();
  const Eigen::Matrix3Xd p = points.colwise() - a, q = target.colwise() - b;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(q * p.transpose(),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d rotation = svd.matrixU() * d * svd.matrixV().transpose();
  const double scale = (svd.singularValues().asDiagonal() * d).trace() / p.squaredNorm();
  return (scale * rotation * p).colwise() + b;
}

struct FitJob {
  std::string name;
  fs::path truth, fitted;  // folders: the clip's wav + true motion, and where the fit goes
};

ClipFit fit_clip(const body::Model& model, const Layout& l, const FitJob& job,
                 const DemoSettings& s, uint32_t seed) {
  const std::string& name = job.name;
  ClipFit result;
  result.name = name;
  const body::Motion truth =
      body::read_motion(job.truth / (name + ".npz"), model.num_betas, model.num_expression);
  fitting::FitOptions options;
  // The keypoints show nothing below the hips: the fit keeps the legs in the speaker's
  // posture (fit --posture).
  options.posture = s.posture == speaker::Posture::Standing ? fitting::Posture::Standing
                                                            : fitting::Posture::Seated;
  fitting::KeypointNoise noise = s.keypoints;
  noise.seed = seed;
  const fs::path folder = l.keypoints / name;
  fs::create_directories(folder);
  const auto detections = fitting::synthetic_keypoints(model, truth, options.camera, noise);
  for (size_t t = 0; t < detections.size(); ++t)
    fitting::write_keypoint_file(fitting::keypoint_file_name(folder, name, (long long)t),
                                 {detections[t]});
  const auto track = fitting::track_person(fitting::read_keypoint_folder(folder), -1);
  fitting::VideoFitter fitter(model, options);
  std::vector<fitting::FrameFit> fits;
  const body::JointSubset subset = body::joint_subset(model);
  for (size_t t = 0; t < track.size(); ++t) {
    fits.push_back(fitter.fit(track[t]));
    const fitting::FrameFit& f = fits.back();
    result.seconds += f.seconds;
    result.medians.push_back(f.reprojection.median);
    const std::vector<double> real = body::posed_joints(model, subset, truth.frame(model, int(t)));
    const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> fitted(f.joints.data(), 3,
                                                                            kBodyJoints);
    const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> ideal(real.data(), 3,
                                                                           kBodyJoints);
    const Eigen::Matrix3Xd aligned = procrustes(fitted, ideal);
    result.joint_sum += (fitted - ideal).colwise().norm().sum();
    result.aligned_sum += (aligned - ideal).colwise().norm().sum();
    result.joints += kBodyJoints;
  }
  // As `fit` writes it: smoothed over time (fit --smooth's default).
  body::write_motion(job.fitted / (name + ".npz"),
                     fitting::smooth_motion(fitting::to_motion(model, fits, truth.frame_rate),
                                            fitting::MotionSmoothing{}));
  fs::copy_file(job.truth / (name + ".wav"), job.fitted / (name + ".wav"),
                fs::copy_options::overwrite_existing);
  return result;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double validation_at(const DemoResult& r, int64_t step) {
  for (const TrainingPoint& p : r.curve)
    if (p.step == step) return p.validation_l1;
  return std::nan("");
}

}  // namespace

DemoSettings DemoSettings::full() {
  DemoSettings s;
  s.name = "full";
  s.speaker_minutes = 2.5;
  s.held_out_clips = 2;
  s.train_minutes = 5;
  s.validate_every = 10;
  s.video_size = 1080;
  s.side_size = 540;
  return s;
}

DemoSettings DemoSettings::quick() {
  DemoSettings s;
  s.name = "quick";
  s.speaker_minutes = 0.75;
  s.held_out_clips = 1;
  s.train_minutes = 0.6;
  s.validate_every = 5;
  s.train.width = 64;  // a narrower network: its short time box then holds 4-5x the steps
  s.video_size = 512;
  s.side_size = 256;
  return s;
}

std::string DemoSettings::describe() const {
  std::string d;
  d += format("settings: %s\n", name.c_str());
  d += format("  synthetic speaker: %.2f minutes of speech, seed %llu, last %d clips held out\n",
              speaker_minutes, static_cast<unsigned long long>(speaker_seed), held_out_clips);
  d += format("  keypoints: %.1f px noise, %.0f %% dropouts, %.0f %% glitching frames\n",
              keypoints.noise_px, 100 * keypoints.dropout, 100 * keypoints.glitch);
  d += format("  posture: %s\n", posture == speaker::Posture::Seated ? "seated (translation held)"
                                 : posture == speaker::Posture::Standing
                                     ? "standing (translation learnt)"
                                     : "found from the data");
  const std::string length = train_steps > 0 ? format("%lld steps", (long long)train_steps)
                                             : format("%.2f minutes", train_minutes);
  d += format("  training: %s, validation every %lld steps, nn::TrainOptions %s\n", length.c_str(),
              static_cast<long long>(validate_every), train.to_json().c_str());
  d += format("  videos: speech %ux%u, side by side 2 x %ux%u, %ux MSAA\n", video_size, video_size,
              side_size, side_size, msaa);
  return d;
}

DemoResult run_demo(const fs::path& destination, const DemoSettings& s, const Progress& progress) {
  if (fs::exists(destination / "data") || fs::exists(destination / "report.md"))
    throw InputError(destination.string() +
                     ": already holds a demo (remove it or choose another --out)");
  // Everything is made in a folder beside the destination and renamed in at the end: an
  // interrupted or failed demo leaves nothing (it once left a partial folder that the next
  // run refused as "already holds a demo").
  io::AtomicFolder folder(destination);
  const fs::path& out = folder.temp_path();
  const Layout l(out);
  DemoResult r;
  const auto begin = Clock::now();
  auto stage = [&](const std::string& name, const std::string& detail, Clock::time_point t) {
    r.stages.push_back({name, since(t), detail});
    progress(format("[%zu] %-10s %6.1f s  %s", r.stages.size(), name.c_str(),
                    r.stages.back().seconds, detail.c_str()));
  };

  // 1. The body model.
  auto t = Clock::now();
  body::write_procedural_model(out / "body.npz");
  const body::Model model = body::load_model(out / "body.npz");
  stage("body",
        format("procedural SMPL-X-layout model, %d vertices -> body.npz",
               int(model.v_template.size() / 3)),
        t);

  // 2. The synthetic speaker, its last clips held out.
  t = Clock::now();
  speaker::SpeakerOptions speaker_options;
  speaker_options.out = l.speaker;
  speaker_options.minutes = s.speaker_minutes;
  speaker_options.seed = s.speaker_seed;
  // body.npz is the built-in model, which gives the same speaker byte for byte: speaker.json
  // then says "procedural" rather than naming the folder the demo is made in, renamed away.
  const speaker::SpeakerSummary summary = speaker::make_speaker(speaker_options);
  const int clips = int(summary.clips.size());
  if (clips < s.held_out_clips + 2)
    throw std::runtime_error(
        format("demo: the speaker has %d clips; %d held out leaves too few to "
               "train on",
               clips, s.held_out_clips));
  fs::create_directories(l.held_out);
  std::vector<std::string> training;
  for (int c = 0; c < clips; ++c) {
    const speaker::ClipSummary& clip = summary.clips[size_t(c)];
    if (c < clips - s.held_out_clips) {
      training.push_back(clip.name);
      continue;
    }
    r.held_out.push_back(clip);
    for (const char* ext : {".wav", ".npz"})
      fs::rename(l.speaker / (clip.name + ext), l.held_out / (clip.name + ext));
  }
  double held_seconds = 0;
  for (const auto& c : r.held_out) held_seconds += c.seconds;
  stage(
      "speaker",
      format("%d clips, %.1f s of espeak-ng speech (voice %s); %zu clips (%.1f s) held out", clips,
             summary.seconds, summary.style.voice.c_str(), r.held_out.size(), held_seconds),
      t);

  // 3. Keypoints and fitting, one clip per worker. The held-out clips are fitted too, into
  // a folder of their own that training never reads: their fit is the evaluation's reference.
  t = Clock::now();
  fs::create_directories(l.fitted);
  fs::create_directories(l.held_out_fitted);
  std::vector<FitJob> jobs;
  jobs.reserve(training.size() + r.held_out.size());
  for (const auto& name : training) jobs.push_back({name, l.speaker, l.fitted});
  for (const auto& clip : r.held_out) jobs.push_back({clip.name, l.held_out, l.held_out_fitted});
  std::vector<ClipFit> fits(jobs.size());
  std::atomic<size_t> next{0};
  std::mutex failure_lock;
  std::exception_ptr failure;
  const unsigned workers =
      std::max(1u, std::min<unsigned>(std::thread::hardware_concurrency(), unsigned(jobs.size())));
  std::vector<std::thread> threads;
  for (unsigned w = 0; w < workers; ++w)
    threads.emplace_back([&] {
      for (size_t i; (i = next++) < jobs.size();) {
        try {
          fits[i] = fit_clip(model, l, jobs[i], s, s.keypoints.seed + uint32_t(i));
        } catch (...) {
          std::lock_guard lock(failure_lock);
          failure = std::current_exception();
        }
      }
    });
  for (auto& thread : threads) thread.join();
  if (failure) std::rethrow_exception(failure);
  std::vector<double> medians;
  double joint = 0, aligned = 0, cpu = 0;
  long long joints = 0;
  for (const ClipFit& f : fits) {
    medians.insert(medians.end(), f.medians.begin(), f.medians.end());
    joint += f.joint_sum, aligned += f.aligned_sum, joints += f.joints, cpu += f.seconds;
  }
  r.fit = {static_cast<long long>(medians.size()), median(medians), 1e3 * joint / double(joints),
           1e3 * aligned / double(joints), 1e3 * cpu / double(medians.size())};
  stage("fit",
        format("%lld frames in %u workers: reprojection median %.2f px, body joints %.1f mm "
               "(%.1f mm Procrustes-aligned), %.1f ms/frame",
               r.fit.frames, workers, r.fit.median_px, r.fit.joint_mm, r.fit.aligned_mm,
               r.fit.ms_per_frame),
        t);

  // 4. Training on the fitted motion, time-boxed.
  t = Clock::now();
  speaker::DatasetOptions data_options;
  data_options.seed = uint32_t(s.train.seed);
  data_options.posture = s.posture;
  const speaker::Dataset data = speaker::Dataset::load(l.fitted, model, data_options);
  Device device;
  {
    // The checkpoint kept is the one train --best keeps (nn::BestCheckpoint): a few minutes
    // of speech overfit within a few hundred steps.
    nn::Trainer trainer(device, data, model, s.train);
    r.mean_pose_validation_l1 = trainer.mean_pose_baseline().mean();
    const nn::ValidationL1 other = trainer.other_clip_baseline();
    r.other_clip_validation_l1 = other.clips > 0 ? other.mean() : HUGE_VAL;
    nn::BestCheckpoint best(r.other_clip_validation_l1);
    auto validate = [&](TrainingPoint& p) {
      const nn::ValidationL1 v = trainer.validate();
      p.validation_l1 = v.mean();
      if (best.offer(v, p.step)) {
        r.best_step = p.step;
        trainer.save(out / "model.safetensors");
      }
    };
    // The box counts training from the end of the first step and its validation, which
    // record the step and the validation pass and, on a cold pipeline cache, compile their
    // kernels (tens of seconds on lavapipe under load): the run trains as long as asked
    // whatever the cache holds, and its result does not depend on the compile time.
    std::optional<Clock::time_point> box;
    auto more = [&] {
      if (s.train_steps > 0) return trainer.steps_done() < s.train_steps;
      return !box || since(*box) < 60 * s.train_minutes;
    };
    while (more()) {
      const nn::Dr2Losses losses = trainer.step();
      TrainingPoint p{trainer.steps_done(), (losses.face + losses.body + losses.hands) / 3, -1};
      if (p.step % s.validate_every == 0 || p.step == 1) validate(p);
      r.curve.push_back(p);
      if (!box) box = Clock::now();
    }
    if (r.curve.back().validation_l1 < 0) validate(r.curve.back());
  }
  io::write_file_atomic(out / "loss.csv", [&](std::ostream& csv) {
    csv << "step,train_l1,validation_l1\n";
    for (const auto& p : r.curve) {
      csv << p.step << ',' << p.train_l1 << ',';
      if (p.validation_l1 >= 0) csv << p.validation_l1;
      csv << '\n';
    }
  });
  stage("train",
        format("%s; %lld steps of %u windows, validation L1 %.4f at the end, %.4f at step %lld "
               "(kept; mean pose %.4f, another clip's motion %.4f)",
               data.summary().c_str(), static_cast<long long>(r.curve.back().step), s.train.batch,
               r.curve.back().validation_l1, validation_at(r, r.best_step),
               static_cast<long long>(r.best_step), r.mean_pose_validation_l1,
               r.other_clip_validation_l1),
        t);

  // 5. Generation for the held-out speech.
  t = Clock::now();
  fs::create_directories(l.generated);
  nn::GestureModel gesture(device, out / "model.safetensors");
  std::vector<body::Motion> generated;
  for (const auto& clip : r.held_out) {
    generated.push_back(generate_motion(gesture, l.held_out / (clip.name + ".wav"), 0));
    body::write_motion(l.generated / (clip.name + ".npz"), generated.back());
  }
  stage("generate", format("%zu held-out clips, %.1f s of speech", r.held_out.size(), held_seconds),
        t);

  // 6. The evaluate table on the held-out clips.
  t = Clock::now();
  // In the checkpoint's parameter space: a PCA fitted on a few seconds of held-out motion
  // would blow its barely varying components up.
  const std::vector<speaker::EvaluationClip> fitted_clips =
      speaker::read_evaluation_clips({l.held_out_fitted, {l.generated}, l.held_out});
  r.evaluation = speaker::evaluate(fitted_clips, model, &gesture.speaker());
  // Against the truth, the next clip's fitted motion is a column too (evaluation.h): the
  // generated motion learnt fitted motion and carries the fit's error (depth, hands), which
  // another clip's truth does not, so "accurate" is judged against it (verdict.h).
  std::vector<speaker::EvaluationClip> truth_clips =
      speaker::read_evaluation_clips({l.held_out, {l.generated}, l.held_out});
  for (size_t i = 0; i < truth_clips.size(); ++i)
    truth_clips[i].captured_other = fitted_clips[(i + 1) % fitted_clips.size()].reference;
  r.evaluation_truth = speaker::evaluate(truth_clips, model, &gesture.speaker());
  r.verdict = speaker::verdict(r.evaluation_truth);
  stage("evaluate", speaker::verdict_summary(r.verdict), t);
  for (const speaker::VerdictLine& line : r.verdict) progress("    " + line.text());

  // 7. Videos and pictures of the first held-out clip.
  const fs::path speech = l.held_out / (r.held_out[0].name + ".wav");
  const body::Motion truth = body::read_motion(l.held_out / (r.held_out[0].name + ".npz"),
                                               model.num_betas, model.num_expression);
  t = Clock::now();
  SpeechVideoOptions video;
  video.width = video.height = s.video_size;
  video.msaa = s.msaa;
  SpeechVideoTimes times;
  render_speech_video(device, model, generated[0], speech, out / "speech.mp4", video, &times);
  stage("speech.mp4",
        format("%lld frames of %ux%u, %.1f frames/s", static_cast<long long>(times.frames),
               s.video_size, s.video_size, times.frames_per_second()),
        t);
  t = Clock::now();
  render_side_by_side(device, model, generated[0], truth, speech, out / "side-by-side.mp4",
                      {s.side_size, s.msaa});
  stage("side-by-side", format("generated | ground truth, 2 x %ux%u", s.side_size, s.side_size), t);
  t = Clock::now();
  render::write_png(out / "contact-sheet.png",
                    render::contact_sheet(device, model, generated[0], {}));
  render::TraceOptions trace;
  trace.size = 540;
  render::write_png(out / "trace.png", render::trace_map(device, model, generated[0], trace));
  render::write_png(out / "trace-truth.png", render::trace_map(device, model, truth, trace));
  render::Chart chart;
  chart.title = "L1 of face, body and hands (normalised units)";
  chart.x_label = "step";
  chart.y_label = "L1";
  render::ChartSeries training_l1{"training L1", {30, 90, 200}},
      validation{"validation L1", {220, 60, 30}};
  validation.markers = true;
  for (const auto& p : r.curve) {
    training_l1.x.push_back(double(p.step)), training_l1.y.push_back(p.train_l1);
    if (p.validation_l1 >= 0)
      validation.x.push_back(double(p.step)), validation.y.push_back(p.validation_l1);
  }
  chart.series = {training_l1, validation};
  chart.lines = {{"mean pose (validation)", {120, 120, 120}, r.mean_pose_validation_l1}};
  render::write_chart(out / "loss.png", chart);
  stage("pictures", "contact-sheet.png, trace.png, trace-truth.png, loss.png", t);

  r.total_seconds = since(begin);
  const fs::path& d = destination;
  r.files = {d / "speech.mp4", d / "side-by-side.mp4", d / "contact-sheet.png",
             d / "trace.png",  d / "loss.png",         d / "report.md",
             d / "index.html", d / "model.safetensors"};
  const std::string md = report_markdown(s, r), html = index_html(s, r);
  io::write_file_atomic(out / "report.md", [&](std::ostream& f) { f << md; });
  io::write_file_atomic(out / "index.html", [&](std::ostream& f) { f << html; });
  folder.commit();
  return r;
}

}  // namespace vkg::pipeline
