#include "pipeline/demo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "body/motion.h"
#include "body/procedural.h"
#include "fitting/accuracy.h"
#include "fitting/fit_folder.h"
#include "fitting/openpose.h"
#include "gesture/gesture_model.h"
#include "gesture/training_log.h"
#include "io/atomic_file.h"
#include "io/atomic_folder.h"
#include "io/error.h"
#include "io/parallel_for.h"
#include "metrics/evaluation.h"
#include "pipeline/demo_report.h"
#include "pipeline/loss_chart.h"
#include "pipeline/side_by_side.h"
#include "pipeline/speech_video.h"
#include "render/pictures.h"
#include "render/sheets.h"
#include "speaker/dataset.h"
#include "synthetic/synthetic.h"

namespace vkg::pipeline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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

// One demo run: its settings, folders, body model and device, and the result each stage adds
// to; each stage is a method, and run() lists them.
class Demo {
 public:
  Demo(const fs::path& out, const DemoSettings& settings, const Progress& progress)
      : s_(settings), l_(out), progress_(progress) {}

  DemoResult run(const fs::path& destination) {
    const auto begin = Clock::now();
    make_body();
    const std::vector<std::string> training = make_speaker();
    fit_clips(training);
    train();
    generate();
    evaluate();
    render_videos();
    draw_pictures();
    r_.total_seconds = since(begin);
    const fs::path& d = destination;
    r_.files = {d / "speech.mp4", d / "side-by-side.mp4", d / "contact-sheet.png",
                d / "trace.png",  d / "loss.png",         d / "report.md",
                d / "index.html", d / "model.safetensors"};
    const std::string md = report_markdown(s_, r_), html = index_html(s_, r_);
    io::write_file_atomic(l_.out / "report.md", [&](std::ostream& f) { f << md; });
    io::write_file_atomic(l_.out / "index.html", [&](std::ostream& f) { f << html; });
    return std::move(r_);
  }

 private:
  // Ends the stage begun at `t`: its time and a progress line.
  void stage(const std::string& name, const std::string& detail, Clock::time_point t) {
    r_.stages.push_back({name, since(t), detail});
    progress_(format("[%zu] %-10s %6.1f s  %s", r_.stages.size(), name.c_str(),
                     r_.stages.back().seconds, detail.c_str()));
  }

  void make_body();
  std::vector<std::string> make_speaker();  // the training clips' names
  void fit_clips(const std::vector<std::string>& training);
  void train();
  void generate();
  void evaluate();
  void render_videos();
  void draw_pictures();

  const DemoSettings& s_;
  const Layout l_;
  const Progress& progress_;
  DemoResult r_;
  body::Model model_;
  Device device_;
  gesture::TrainingLog log_;
  gesture::ValidationL1 mean_pose_;
  std::unique_ptr<gesture::GestureModel> gesture_;  // the checkpoint kept
  std::vector<body::Motion> generated_;             // per held-out clip
  body::Motion truth_;                              // the first held-out clip's
  double held_seconds_ = 0;
};

void Demo::make_body() {
  const auto t = Clock::now();
  body::write_procedural_model(l_.out / "body.npz");
  model_ = body::load_model(l_.out / "body.npz");
  stage("body",
        format("procedural SMPL-X-layout model, %d vertices -> body.npz",
               int(model_.v_template.size() / 3)),
        t);
}

// The synthetic speaker, its last clips held out.
std::vector<std::string> Demo::make_speaker() {
  const auto t = Clock::now();
  synthetic::SpeakerOptions options;
  options.out = l_.speaker;
  options.minutes = s_.speaker_minutes;
  options.seed = s_.speaker_seed;
  // body.npz is the built-in model, which gives the same speaker byte for byte: speaker.json
  // then says "procedural" rather than naming the folder the demo is made in, renamed away.
  const synthetic::SpeakerSummary summary = synthetic::make_speaker(options);
  const int clips = int(summary.clips.size());
  if (clips < s_.held_out_clips + 2)
    throw std::runtime_error(
        format("demo: the speaker has %d clips; %d held out leaves too few to train on", clips,
               s_.held_out_clips));
  fs::create_directories(l_.held_out);
  std::vector<std::string> training;
  for (int c = 0; c < clips; ++c) {
    const synthetic::ClipSummary& clip = summary.clips[size_t(c)];
    if (c < clips - s_.held_out_clips) {
      training.push_back(clip.name);
      continue;
    }
    r_.held_out.push_back(clip);
    held_seconds_ += clip.seconds;
    for (const char* ext : {".wav", ".npz"})
      fs::rename(l_.speaker / (clip.name + ext), l_.held_out / (clip.name + ext));
  }
  stage(
      "speaker",
      format("%d clips, %.1f s of espeak-ng speech (voice %s); %zu clips (%.1f s) held out", clips,
             summary.seconds, summary.style.voice.c_str(), r_.held_out.size(), held_seconds_),
      t);
  return training;
}

// Each clip through the paper's video path, one clip per worker: keypoints written as
// OpenPose JSON, then fitted as `fit` fits a folder, and compared with the truth. The held-out
// clips are fitted too, into a folder of their own that training never reads: their fit is
// the evaluation's reference.
void Demo::fit_clips(const std::vector<std::string>& training) {
  const auto t = Clock::now();
  struct Job {
    std::string name;
    fs::path truth, fitted;  // folders: the clip's wav + true motion, and where the fit goes
  };
  std::vector<Job> jobs;
  for (const auto& name : training) jobs.push_back({name, l_.speaker, l_.fitted});
  for (const auto& clip : r_.held_out) jobs.push_back({clip.name, l_.held_out, l_.held_out_fitted});
  fs::create_directories(l_.fitted);
  fs::create_directories(l_.held_out_fitted);
  fitting::FolderFitOptions options;
  // The keypoints show nothing below the hips: the fit keeps the legs in the speaker's
  // posture (fit --posture).
  options.fit.posture = s_.posture == speaker::Posture::Standing ? fitting::Posture::Standing
                                                                 : fitting::Posture::Seated;
  std::vector<fitting::FolderFit> fits(jobs.size());
  std::vector<fitting::JointError> errors(jobs.size());
  io::parallel_for(jobs.size(), [&](size_t i) {
    const Job& job = jobs[i];
    const body::Motion truth =
        body::read_motion(job.truth / (job.name + ".npz"), model_.num_betas, model_.num_expression);
    fitting::KeypointNoise noise = s_.keypoints;
    noise.seed = s_.keypoints.seed + uint32_t(i);
    const fs::path folder = l_.keypoints / job.name;
    fs::create_directories(folder);
    const auto detections = fitting::synthetic_keypoints(model_, truth, options.fit.camera, noise);
    for (size_t f = 0; f < detections.size(); ++f)
      fitting::write_keypoint_file(fitting::keypoint_file_name(folder, job.name, (long long)f),
                                   {detections[f]});
    fitting::FolderFitOptions clip_options = options;
    clip_options.frame_rate = truth.frame_rate;
    fits[i] = fitting::fit_keypoint_folder(model_, folder, clip_options);
    errors[i] = fitting::body_joint_error(model_, fits[i].fits, truth);
    body::write_motion(job.fitted / (job.name + ".npz"), fits[i].motion);
    fs::copy_file(job.truth / (job.name + ".wav"), job.fitted / (job.name + ".wav"),
                  fs::copy_options::overwrite_existing);
  });
  std::vector<double> medians;
  double seconds = 0;
  fitting::JointError error;
  for (size_t i = 0; i < jobs.size(); ++i) {
    for (const fitting::FrameFit& f : fits[i].fits) medians.push_back(f.reprojection.median);
    seconds += fits[i].seconds;
    error += errors[i];
  }
  std::nth_element(medians.begin(), medians.begin() + long(medians.size() / 2), medians.end());
  r_.fit = {static_cast<long long>(medians.size()), medians[medians.size() / 2], error.mean_mm(),
            error.aligned_mean_mm(), 1e3 * seconds / double(medians.size())};
  stage("fit",
        format("%lld frames in %u workers: reprojection median %.2f px, body joints %.1f mm "
               "(%.1f mm Procrustes-aligned), %.1f ms/frame",
               r_.fit.frames, io::parallel_workers(jobs.size()), r_.fit.median_px, r_.fit.joint_mm,
               r_.fit.aligned_mm, r_.fit.ms_per_frame),
        t);
}

// Training on the fitted motion, time-boxed (or for --train-steps); the checkpoint kept is
// the one train --best keeps (gesture::BestCheckpoint): a few minutes of speech overfit within a
// few hundred steps.
void Demo::train() {
  const auto t = Clock::now();
  speaker::DatasetOptions data_options;
  data_options.seed = uint32_t(s_.train.seed);
  data_options.posture = s_.posture;
  const speaker::Dataset data = speaker::Dataset::load(l_.fitted, model_, data_options);
  gesture::Trainer trainer(device_, data, model_, s_.train);
  mean_pose_ = trainer.mean_pose_baseline();
  r_.mean_pose_validation_l1 = mean_pose_.mean();
  const gesture::ValidationL1 other = trainer.other_clip_baseline();
  r_.other_clip_validation_l1 = other.clips > 0 ? other.mean() : HUGE_VAL;
  gesture::BestCheckpoint best(r_.other_clip_validation_l1);
  gesture::TrainingHooks hooks;
  hooks.on_step = [&](const gesture::TrainingRecord& record) {
    log_.add(record);
    r_.curve.push_back(
        {record.step, record.losses.l1(), record.validation ? record.validation->mean() : -1});
  };
  const gesture::TrainingLimits limits{.steps = s_.train_steps,
                                       .minutes = s_.train_steps > 0 ? 0 : s_.train_minutes,
                                       .validate_every = s_.validate_every,
                                       .validate_first = true};
  gesture::run_training(trainer, limits, best, l_.out / "model.safetensors", hooks);
  r_.best_step = best.step();
  log_.write(l_.out / "loss.csv");
  const TrainingPoint& last = r_.curve.back();
  double kept = std::nan("");
  for (const TrainingPoint& p : r_.curve)
    if (p.step == r_.best_step) kept = p.validation_l1;
  stage("train",
        format("%s; %lld steps of %u windows, validation L1 %.4f at the end, %.4f at step %lld "
               "(kept; mean pose %.4f, another clip's motion %.4f)",
               data.summary().c_str(), static_cast<long long>(last.step), s_.train.batch,
               last.validation_l1, kept, static_cast<long long>(r_.best_step),
               r_.mean_pose_validation_l1, r_.other_clip_validation_l1),
        t);
}

// Generation for the held-out speech.
void Demo::generate() {
  const auto t = Clock::now();
  fs::create_directories(l_.generated);
  gesture_ = std::make_unique<gesture::GestureModel>(device_, l_.out / "model.safetensors");
  for (const auto& clip : r_.held_out) {
    generated_.push_back(generate_motion(*gesture_, l_.held_out / (clip.name + ".wav"), 0));
    body::write_motion(l_.generated / (clip.name + ".npz"), generated_.back());
  }
  truth_ = body::read_motion(l_.held_out / (r_.held_out[0].name + ".npz"), model_.num_betas,
                             model_.num_expression);
  stage("generate",
        format("%zu held-out clips, %.1f s of speech", r_.held_out.size(), held_seconds_), t);
}

// The evaluate table on the held-out clips.
void Demo::evaluate() {
  const auto t = Clock::now();
  // In the checkpoint's parameter space: a PCA fitted on a few seconds of held-out motion
  // would blow its barely varying components up.
  const std::vector<metrics::EvaluationClip> fitted_clips =
      metrics::read_evaluation_clips({l_.held_out_fitted, {l_.generated}, l_.held_out});
  r_.evaluation = metrics::evaluate(fitted_clips, model_, &gesture_->speaker());
  // Against the truth, the next clip's fitted motion is a column too (evaluation.h): the
  // generated motion learnt fitted motion and carries the fit's error (depth, hands), which
  // another clip's truth does not, so "accurate" is judged against it (verdict.h).
  std::vector<metrics::EvaluationClip> truth_clips =
      metrics::read_evaluation_clips({l_.held_out, {l_.generated}, l_.held_out});
  for (size_t i = 0; i < truth_clips.size(); ++i)
    truth_clips[i].captured_other = fitted_clips[(i + 1) % fitted_clips.size()].reference;
  r_.evaluation_truth = metrics::evaluate(truth_clips, model_, &gesture_->speaker());
  r_.verdict = metrics::verdict(r_.evaluation_truth);
  stage("evaluate", metrics::verdict_summary(r_.verdict), t);
  for (const metrics::VerdictLine& line : r_.verdict) progress_("    " + line.text());
}

// The videos of the first held-out clip.
void Demo::render_videos() {
  const fs::path speech = l_.held_out / (r_.held_out[0].name + ".wav");
  auto t = Clock::now();
  SpeechVideoOptions video;
  video.width = video.height = s_.video_size;
  video.msaa = s_.msaa;
  SpeechVideoTimes times;
  render_speech_video(device_, model_, generated_[0], speech, l_.out / "speech.mp4", video, &times);
  stage("speech.mp4",
        format("%lld frames of %ux%u, %.1f frames/s", static_cast<long long>(times.frames),
               s_.video_size, s_.video_size, times.frames_per_second()),
        t);
  t = Clock::now();
  render_side_by_side(device_, model_, generated_[0], truth_, speech, l_.out / "side-by-side.mp4",
                      {s_.side_size, s_.msaa});
  stage("side-by-side", format("generated | ground truth, 2 x %ux%u", s_.side_size, s_.side_size),
        t);
}

// The pictures of the first held-out clip, and the loss curve.
void Demo::draw_pictures() {
  const auto t = Clock::now();
  render::write_png(l_.out / "contact-sheet.png",
                    render::contact_sheet(device_, model_, generated_[0], {}));
  render::TraceOptions trace;
  trace.size = 540;
  render::write_png(l_.out / "trace.png", render::trace_map(device_, model_, generated_[0], trace));
  render::write_png(l_.out / "trace-truth.png", render::trace_map(device_, model_, truth_, trace));
  write_loss_chart(l_.out / "loss.png", log_, mean_pose_);
  stage("pictures", "contact-sheet.png, trace.png, trace-truth.png, loss.png", t);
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
  d += format("  training: %s, validation every %lld steps, gesture::TrainOptions %s\n",
              length.c_str(), static_cast<long long>(validate_every), train.to_json().c_str());
  d += format("  videos: speech %ux%u, side by side 2 x %ux%u, %ux MSAA\n", video_size, video_size,
              side_size, side_size, msaa);
  return d;
}

DemoResult run_demo(const fs::path& destination, const DemoSettings& s, const Progress& progress) {
  if (fs::exists(destination / "data") || fs::exists(destination / "report.md"))
    throw InputError(destination.string() +
                     ": already holds a demo (remove it or choose another --out)");
  // Everything is made in a folder beside the destination and renamed in at the end: an
  // interrupted or failed demo leaves nothing, not a partial folder that the next run would
  // refuse as "already holds a demo".
  io::AtomicFolder folder(destination);
  DemoResult r = Demo(folder.temp_path(), s, progress).run(destination);
  folder.commit();
  return r;
}

}  // namespace vkg::pipeline
