// vkgesture train: the audio2gestures network on one speaker folder (*.wav + *.npz pairs),
// the DR² step replayed on the device; checkpoints atomically every --checkpoint-every steps,
// at the end and on SIGINT/SIGTERM/SIGHUP; --resume continues the run in --out exactly.
// Under mpirun, data-parallel over the ranks (gesture::Trainer): rank 0 alone prints, logs
// and writes checkpoints.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "body/model.h"
#include "body/procedural.h"
#include "gesture/checkpoint.h"
#include "gesture/training_log.h"
#include "gesture/weights.h"
#include "io/atomic_file.h"
#include "io/error.h"
#include "io/outputs.h"
#include "io/remove_on_signal.h"
#include "parallel/communicator.h"
#include "pipeline/loss_chart.h"
#include "runtime/device.h"
#include "speaker/beat2_folder.h"
#include "speaker/dataset.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

std::atomic<int> g_stop_signal{0};

// The first signal stops training after the step in flight (the checkpoint is written); a
// second one ends the process at once, removing the partial files (io/remove_on_signal.h).
extern "C" void request_stop(int signal) {
  if (g_stop_signal) io::cleanup_and_die(signal);
  g_stop_signal = signal;
}

const char* signal_name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "SIGHUP";
}

struct TrainArgs {
  std::filesystem::path data, out, model, log, plot, best;
  std::string speaker;  // a BEAT2 folder's
  int64_t steps = 2000;
  double minutes = 0;  // 0: no time budget
  int64_t checkpoint_every = 500;
  int64_t validate_every = 100;
  bool resume = false;
  bool no_gan = false;
  bool translation = false, no_translation = false;
  gesture::TrainOptions options;
  // The job's ranks (parallel::world()): one process unless mpirun started this one.
  parallel::Communicator* ranks = nullptr;
};

// The shortest text that reads back as `v` (2e-4, not 0.00020000000000000001).
std::string shown(double v) {
  char text[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}
std::string shown(uint64_t v) {
  return std::to_string(v);
}

std::string shown(const std::string& v) {
  return v;
}

// --resume continues the run exactly, so its options are the checkpoint's: one given on this
// command line that differs is refused, one not given is taken from the checkpoint (and said).
template <class T>
void take_saved(const CLI::App& cmd, const char* option, T& value, T saved,
                const std::string& where, std::vector<std::string>& taken) {
  if (value == saved) return;
  if (cmd.count(option) > 0)
    throw InputError(std::string(option) + " " + shown(value) + ": the run in " + where +
                     " was trained with " + option + " " + shown(saved) +
                     "; --resume continues a run with its own options");
  value = saved;
  taken.push_back(std::string(option) + " " + shown(saved));
}

void take_saved_flag(const CLI::App& cmd, const char* flag, bool& given, bool saved,
                     const std::string& where, std::vector<std::string>& taken) {
  if (given == saved) return;
  if (given && cmd.count(flag) > 0)
    throw InputError(std::string(flag) + ": the run in " + where + " was trained without " + flag +
                     "; --resume continues a run with its own options");
  given = saved;
  if (saved) taken.push_back(flag);
}

void take_saved_options(const CLI::App& cmd, const io::SafeTensors& checkpoint,
                        const std::string& where, TrainArgs& args) {
  const gesture::TrainOptions saved = gesture::TrainOptions::from_json(
      gesture::metadata(checkpoint, "vkgesture.config", where), where);
  gesture::TrainOptions& o = args.options;
  std::vector<std::string> taken;
  uint64_t batch = o.batch, width = o.width;
  take_saved(cmd, "--batch", batch, uint64_t(saved.batch), where, taken);
  take_saved(cmd, "--width", width, uint64_t(saved.width), where, taken);
  o.batch = uint32_t(batch);
  o.width = uint32_t(width);
  take_saved(cmd, "--seed", o.seed, saved.seed, where, taken);
  take_saved(cmd, "--sigma", o.sigma, saved.sigma, where, taken);
  take_saved(cmd, "--lr", o.lr, saved.lr, where, taken);
  take_saved(cmd, "--validation-fraction", o.validation_fraction, saved.validation_fraction, where,
             taken);
  take_saved(cmd, "--w-l1", o.losses.w_l1, saved.losses.w_l1, where, taken);
  take_saved(cmd, "--w-velocity", o.losses.w_velocity, saved.losses.w_velocity, where, taken);
  take_saved(cmd, "--w-first", o.losses.w_first, saved.losses.w_first, where, taken);
  take_saved(cmd, "--w-gan", o.losses.w_gan, saved.losses.w_gan, where, taken);
  take_saved(cmd, "--window-starts", o.window_starts, saved.window_starts, where, taken);
  take_saved_flag(cmd, "--no-gan", args.no_gan, !saved.gan, where, taken);
  o.noise_frames = saved.noise_frames;  // not an option: always the checkpoint's
  // The posture: the network's outputs say whether the run predicted translation.
  const bool standing = gesture::weights_config(checkpoint, where).translation;
  if (standing ? args.no_translation : args.translation)
    throw InputError(std::string(standing ? "--no-translation" : "--translation") +
                     ": the run in " + where + " was trained " + (standing ? "with" : "without") +
                     " translation");
  args.translation = standing;
  args.no_translation = !standing;
  if (!taken.empty()) {
    std::string list;
    for (const auto& t : taken) list += (list.empty() ? "" : ", ") + t;
    std::printf("resuming with the checkpoint's %s\n", list.c_str());
  }
}

// The outputs checked against the inputs and each other, stale temporaries removed, and for
// --resume the checkpoint read and its options taken.
std::optional<io::SafeTensors> prepare(const CLI::App& cmd, TrainArgs& args) {
  if (args.log.empty()) args.log = std::filesystem::path(args.out).replace_extension(".loss.csv");
  if (args.plot.empty()) args.plot = std::filesystem::path(args.log).replace_extension(".png");
  {
    // Every output against every input (the data folder's files included) and each other,
    // with the defaults derived above.
    std::vector<std::filesystem::path> inputs{args.data};
    if (!args.model.empty()) inputs.push_back(args.model);
    io::Outputs outputs(inputs);
    outputs.add(args.out, "--out");
    outputs.add(args.log, "--log");
    outputs.add(args.plot, "--plot");
    if (!args.best.empty()) outputs.add(args.best, "--best");
  }
  // A checkpoint is megabytes: what a killed run was writing is not left to pile up.
  if (args.ranks->root())
    for (const auto* path : {&args.out, &args.log, &args.plot, &args.best})
      if (!path->empty()) io::remove_stale_temps(*path);
  if (args.resume && !std::filesystem::exists(args.out))
    throw InputError(args.out.string() + ": --resume needs the checkpoint of the run to continue");
  std::optional<io::SafeTensors> checkpoint;
  if (args.resume) {
    checkpoint = io::read_safetensors(args.out);
    take_saved_options(cmd, *checkpoint, args.out.string(), args);
    gesture::checkpoint_step(*checkpoint, args.out.string());
  }
  args.options.gan = !args.no_gan;
  // From the start: a signal while the data loads still ends with a checkpoint. SIGHUP too
  // (a closed terminal or ssh session), which would otherwise end the run with no checkpoint.
  io::handle_interrupts(request_stop);
  return checkpoint;
}

// The speaker's dataset as --data, --model and the posture flags say; for --resume, the
// run's own speaker.
speaker::Dataset load_data(const TrainArgs& args, const body::Model& model,
                           const std::optional<io::SafeTensors>& checkpoint) {
  speaker::DatasetOptions data_options;
  data_options.seed = uint32_t(args.options.seed);
  data_options.validation_fraction = args.options.validation_fraction;
  data_options.speaker = args.speaker;
  if (args.translation) data_options.posture = speaker::Posture::Standing;
  if (args.no_translation) data_options.posture = speaker::Posture::Seated;
  speaker::Dataset data = speaker::Dataset::load(args.data, model, data_options);
  std::printf("dataset: %s\n", data.summary().c_str());
  std::fflush(stdout);
  // The normalisation, body basis and constants come from the training clips; a resumed run
  // on other data (or other clips) would silently train another speaker. The checkpoint's
  // speaker is compared as read back, so one written before a field was recorded compares
  // with that field's default.
  if (!checkpoint) return data;
  const std::string where = args.out.string();
  const speaker::SpeakerModel saved = speaker::SpeakerModel::from_json(
      gesture::metadata(*checkpoint, "vkgesture.speaker", where), where);
  if (saved.feature_source != data.speaker().feature_source)
    throw InputError("--data " + args.data.string() + ": its clips have " +
                     to_string(data.speaker().feature_source) + " features, but the run in " +
                     where + " was trained on " + to_string(saved.feature_source) +
                     " ones; --resume needs the run's own --data");
  if (data.speaker().to_json() != saved.to_json())
    throw InputError("--data " + args.data.string() + ": not the speaker data of the run in " +
                     where +
                     " (its normalisation statistics and body basis differ); --resume needs the "
                     "run's own --data and --model");

  return data;
}

// Each step into the log; a line per validation, and a progress line on a terminal.
gesture::TrainingHooks progress_hooks(const TrainArgs& args, bool terminal,
                                      gesture::TrainingLog& log) {
  gesture::TrainingHooks hooks;
  hooks.stop = [] { return g_stop_signal != 0; };
  hooks.on_step = [&args, terminal, &log](const gesture::TrainingRecord& r) {
    log.add(r);
    const gesture::Dr2Losses& l = r.losses;
    if (const auto& v = r.validation) {
      std::printf(
          "%sstep %lld: train L1 face %.4f body %.4f hands %.4f, validation L1 face %.4f "
          "body %.4f hands %.4f, liveliness %.4g, jitter %.4g, seams visible %d of %d, %.1f "
          "windows/s\n",
          terminal ? "\r" : "", static_cast<long long>(r.step), l.face, l.body, l.hands, v->face,
          v->body, v->hands, v->liveliness, v->jitter, v->seams_visible, v->seams,
          r.windows_per_second);
      std::fflush(stdout);  // a log file follows the run, not its end
    } else if (terminal) {
      std::printf("\rstep %lld/%lld  L1 %.4f  velocity %.4f  %.1f windows/s   ",
                  static_cast<long long>(r.step), static_cast<long long>(args.steps), l.l1(),
                  l.velocity, r.windows_per_second);
      std::fflush(stdout);
    }
  };
  return hooks;
}

// Over several ranks: how many, and the time per step spent communicating (the gradient means
// alone, and all collectives, BatchNorm's statistics included), waits for slower ranks
// included.
std::string ranks_summary(const gesture::Trainer& trainer, int64_t steps) {
  const int n = trainer.ranks().size();
  if (n == 1 || steps == 0) return "";
  char text[160];
  std::snprintf(text, sizeof text,
                " over %d ranks (%u windows each): allreduce %.1f ms/step, all communication "
                "%.1f ms/step%s",
                n, trainer.options().batch / uint32_t(n), 1e3 * trainer.gradient_seconds() / steps,
                1e3 * trainer.communication_seconds() / steps,
                trainer.options().sync_batchnorm ? " (sync BatchNorm)" : "");
  return text;
}

void print_summary(const TrainArgs& args, const gesture::Trainer& trainer,
                   const gesture::BestCheckpoint& best, bool terminal, double seconds,
                   int64_t steps) {
  std::printf(
      "%s%s: %lld steps of %u windows in %.1f s%s%s; loss curve %s and %s; device memory %.1f "
      "MB\n",
      terminal ? "\n" : "", args.out.string().c_str(), static_cast<long long>(trainer.steps_done()),
      args.options.batch, seconds, ranks_summary(trainer, steps).c_str(),
      g_stop_signal ? " (interrupted: checkpoint written)" : "", args.log.string().c_str(),
      args.plot.string().c_str(), double(trainer.device_bytes()) / 1e6);
  if (best.step() >= 0) {
    const gesture::ValidationL1& v = best.validation();
    std::printf(
        "best checkpoint at step %lld: %s (validation L1 %.4f, mean of parts; liveliness %.2f, "
        "jitter %.2f, seams visible %d of %d%s)\n",
        static_cast<long long>(best.step()), args.best.string().c_str(), v.mean(), v.liveliness,
        v.jitter, v.seams_visible, v.seams,
        v.wanted() ? "" : "; no validation was both lively and smooth enough");
  }
}

void run_train(const CLI::App& cmd, TrainArgs& args) {
  args.ranks = &parallel::world();
  const bool root = args.ranks->root();
  // Every rank runs the same loop; rank 0 speaks for them (errors still reach stderr).
  if (!root && !std::freopen("/dev/null", "w", stdout))
    throw std::runtime_error("rank " + std::to_string(args.ranks->rank()) +
                             ": cannot silence stdout");
  const std::optional<io::SafeTensors> checkpoint = prepare(cmd, args);
  if (cmd.count("--validation-fraction") > 0 && speaker::has_beat2_split(args.data))
    throw InputError("--validation-fraction: " + args.data.string() +
                     " is a BEAT2 folder whose train_test_split.csv gives the split");
  const body::Model model =
      args.model.empty() ? body::load_procedural_model() : body::load_model(args.model);
  const speaker::Dataset data = load_data(args, model, checkpoint);
  Device device;
  gesture::Trainer trainer(device, data, model, args.options, *args.ranks);
  gesture::TrainingLog log;
  if (checkpoint) {
    trainer.resume(*checkpoint, args.out.string());
    log = gesture::TrainingLog::continued(args.log, trainer.steps_done());
    std::printf("resumed at step %lld\n", static_cast<long long>(trainer.steps_done()));
  }
  gesture::ValidationL1 baseline = trainer.mean_pose_baseline();
  const gesture::ValidationL1 other = trainer.other_clip_baseline();
  std::printf("validation mean-pose baseline L1: face %.4f, body %.4f, hands %.4f (%zu clips)\n",
              baseline.face, baseline.body, baseline.hands, baseline.clips);
  if (other.clips > 0)
    std::printf(
        "validation another clip's motion L1: face %.4f, body %.4f, hands %.4f (mean %.4f; "
        "--best keeps no checkpoint above it)\n",
        other.face, other.body, other.hands, other.mean());
  std::fflush(stdout);

  const bool terminal = ::isatty(STDOUT_FILENO);
  using Clock = std::chrono::steady_clock;
  const auto begin = Clock::now();
  // The best of this invocation: a resumed run starts its search afresh.
  gesture::BestCheckpoint best(other.clips > 0 ? other.mean() : HUGE_VAL);
  // The step of the checkpoint in --out, which a failure leaves for --resume.
  int64_t saved = checkpoint ? trainer.steps_done() : -1;
  gesture::TrainingHooks hooks = progress_hooks(args, terminal, log);
  // The log first: a kill between the two leaves rows past the checkpoint, which a resumed run
  // drops (TrainingLog::continued), rather than a gap before it.
  hooks.on_checkpoint = [&](int64_t step) {
    if (root) {
      log.write(args.log);
      trainer.save(args.out);
    }
    saved = step;
  };
  const int64_t first_step = trainer.steps_done();
  const gesture::TrainingLimits limits{.steps = args.steps,
                                       .minutes = args.minutes,
                                       .validate_every = args.validate_every,
                                       .checkpoint_every = args.checkpoint_every};
  try {
    gesture::run_training(trainer, limits, best, args.best, hooks);
    if (root) {
      // The log, the plot and the checkpoint are one set: the log and the plot go to temporary
      // files first, then the checkpoint (atomic itself), then the two are renamed in, so a failure
      // writing any of them leaves the previous set as it was (never a new log and checkpoint
      // beside an old plot).
      io::AtomicFile log_file(args.log), plot(args.plot);
      io::write_to(log_file, [&](std::ostream& out) { log.write(out); });
      const bool plotted = pipeline::write_loss_chart(plot.temp_path(), log, baseline);
      trainer.save(args.out);
      log_file.commit();
      if (plotted) plot.commit();
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(
        "training failed after step " + std::to_string(trainer.steps_done()) + ": " + e.what() +
        (saved >= 0 ? "; " + args.out.string() + " holds the checkpoint of step " +
                          std::to_string(saved) + " (--resume continues from it)"
                    : "; no checkpoint was written"));
  }
  print_summary(args, trainer, best, terminal,
                std::chrono::duration<double>(Clock::now() - begin).count(),
                trainer.steps_done() - first_step);
  if (const int signal = g_stop_signal)
    throw Interrupted(signal, std::string(signal_name(signal)) + ": training stopped at step " +
                                  std::to_string(trainer.steps_done()) + " of " +
                                  std::to_string(args.steps) + "; checkpoint " + args.out.string() +
                                  " written (--resume continues it)");
}

}  // namespace

void add_train(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand("train", "Train the audio2gestures network on a speaker folder");
  cmd->add_option("--data", args->data,
                  "Speaker folder: NAME.wav + NAME.npz pairs, or a BEAT2 folder (smplxflame_30/, "
                  "wave16k/, train_test_split.csv)")
      ->required();
  cmd->add_option("--speaker", args->speaker,
                  "A BEAT2 folder's speaker: its number, name or NUMBER_NAME (2, scott, 2_scott)");
  cmd->add_option("--out", args->out, "Checkpoint .safetensors (written atomically)")->required();
  cmd->add_option("--model", args->model, "SMPL-X body model .npz (default: the procedural one)");
  cmd->add_option("--steps", args->steps, "Total training steps")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--minutes", args->minutes,
                  "Stop after this much training time, counted from the end of the first step "
                  "(checkpoint written)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--batch", args->options.batch, "Windows per step")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--sigma", args->options.sigma, "Noise of seed Eq. 1 (normalised units)")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  cmd->add_option("--lr", args->options.lr, "Adam learning rate")
      ->check(CLI::Range(1e-8, 1.0))
      ->capture_default_str();
  cmd->add_option("--window-starts", args->options.window_starts,
                  "Where training windows start: 'any' frame of a training clip, or the "
                  "dataset's 'strided' starts (every 32 frames)")
      ->check(CLI::IsMember({"any", "strided"}))
      ->capture_default_str();
  cmd->add_option("--width", args->options.width, "Network width (256: docs/design.md's table)")
      ->check(CLI::Range(8, 1024))
      ->capture_default_str();
  cmd->add_flag("--no-gan", args->no_gan, "Reconstruction only: no discriminator");
  gesture::Dr2Options& w = args->options.losses;
  cmd->add_option("--w-l1", w.w_l1, "Weight of the paired L1 on face, body and hands")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--w-velocity", w.w_velocity, "Weight of the L1 on frame-to-frame velocity")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--w-first", w.w_first, "Weight of the first frame's L1 to the initial pose")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--w-gan", w.w_gan, "Weight of the generator's least-squares GAN loss")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  auto* translation = cmd->add_flag(
      "--translation", args->translation,
      "A standing speaker: the body decoder also predicts the translation (38 outputs); by "
      "default chosen from how far the training clips' pelvis moves");
  cmd->add_flag("--no-translation", args->no_translation,
                "A seated speaker: translation held at the speaker's mean")
      ->excludes(translation);
  cmd->add_option("--validation-fraction", args->options.validation_fraction,
                  "Share of the clips held out for validation (split by clip)")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  cmd->add_flag("--sync-bn,!--no-sync-bn", args->options.sync_batchnorm,
                "Under mpirun: BatchNorm on the statistics of every rank's windows together, so "
                "N ranks train as one process with the whole batch (default on; --no-sync-bn "
                "normalises each rank's share alone, with fewer pauses per step)");
  cmd->add_option("--seed", args->options.seed, "Seed of initialisation, split and batches")
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume, "Continue the run whose checkpoint is --out");
  cmd->add_option("--checkpoint-every", args->checkpoint_every, "Steps between checkpoints")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--validate-every", args->validate_every, "Steps between validation passes")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--log", args->log, "Loss curve CSV (default: OUT with .loss.csv)");
  cmd->add_option("--plot", args->plot, "Loss curve PNG (default: the CSV with .png)");
  cmd->add_option("--best", args->best,
                  "Also keep here the checkpoint whose generated validation clips move as the "
                  "motion does, smoothly, with the lowest L1 (gesture::BestCheckpoint)");
  cmd->callback([cmd, args] { run_train(*cmd, *args); });
}

}  // namespace vkg::cli
