// vkgesture train: the audio2gestures network on one speaker folder (*.wav + *.npz pairs),
// the DR² step replayed on the device; checkpoints atomically every --checkpoint-every steps,
// at the end and on SIGINT/SIGTERM; --resume continues the run in --out exactly.
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "body/model.h"
#include "body/procedural.h"
#include "io/atomic_file.h"
#include "io/error.h"
#include "io/outputs.h"
#include "nn/trainer.h"
#include "render/chart.h"
#include "runtime/device.h"
#include "speaker/dataset.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

std::atomic<int> g_stop_signal{0};

extern "C" void request_stop(int signal) {
  g_stop_signal = signal;
}

struct TrainArgs {
  std::filesystem::path data, out, model, log, plot, best;
  int64_t steps = 2000;
  double minutes = 0;  // 0: no time budget
  int64_t checkpoint_every = 500;
  int64_t validate_every = 100;
  bool resume = false;
  bool no_gan = false;
  bool translation = false, no_translation = false;
  nn::TrainOptions options;
};

std::string csv_row(int64_t step, const nn::Dr2Losses& l, const nn::ValidationL1* v,
                    double windows_per_second) {
  char row[400];
  int n = std::snprintf(row, sizeof row, "%lld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,",
                        static_cast<long long>(step), l.face, l.body, l.hands, l.velocity,
                        l.first_x, l.first_y, l.gan_generator, l.gan_discriminator);
  if (v)
    n += std::snprintf(row + n, sizeof row - size_t(n), "%.6f,%.6f,%.6f,", v->face, v->body,
                       v->hands);
  else
    n += std::snprintf(row + n, sizeof row - size_t(n), ",,,");
  std::snprintf(row + n, sizeof row - size_t(n), "%.2f", windows_per_second);
  return row;
}

constexpr const char* kCsvHeader =
    "step,face,body,hands,velocity,first_x,first_y,gan_generator,gan_discriminator,"
    "val_face,val_body,val_hands,windows_per_second";

// The rows of an earlier run up to `step`, so that a resumed run's log continues it.
std::vector<std::string> earlier_rows(const std::filesystem::path& log, int64_t step) {
  std::vector<std::string> rows;
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    // A row that does not start with a step number is not ours: dropped, not fatal.
    char* end = nullptr;
    long long row_step = std::strtoll(line.c_str(), &end, 10);
    if (end != line.c_str() && *end == ',' && row_step <= step) rows.push_back(line);
  }
  return rows;
}

void write_log(const std::filesystem::path& log, const std::vector<std::string>& rows) {
  io::write_file_atomic(log, [&](std::ostream& out) {
    out << kCsvHeader << "\n";
    for (const auto& r : rows) out << r << "\n";
  });
}

// The loss curve as a picture: the training L1 (averaged over the three parts, with a moving
// average over 20 steps), the validation L1 per part and the mean-pose baseline of each.
void write_plot(const std::filesystem::path& path, const std::vector<std::string>& rows,
                const nn::ValidationL1& baseline) {
  render::Chart chart;
  chart.title = "training: L1 in normalised units (validation: dots; mean pose: dashed)";
  chart.x_label = "step";
  chart.y_label = "L1";
  render::ChartSeries train{"training L1 (mean of parts)", {150, 150, 150}, {}, {}, false, 1};
  render::ChartSeries average{"training L1, 20-step average", {30, 30, 30}, {}, {}, false, 2};
  const std::array<std::array<uint8_t, 3>, 3> colours{
      {{214, 96, 40}, {40, 110, 200}, {40, 160, 80}}};
  const char* parts[] = {"face", "body", "hands"};
  std::vector<render::ChartSeries> validation;
  for (int p = 0; p < 3; ++p)
    validation.push_back({std::string("validation ") + parts[p], colours[p], {}, {}, true, 2});
  for (const std::string& row : rows) {
    std::vector<double> v;
    std::stringstream fields(row);
    for (std::string f; std::getline(fields, f, ',');)
      v.push_back(f.empty() ? std::nan("") : std::strtod(f.c_str(), nullptr));
    if (v.size() < 12) continue;
    train.x.push_back(v[0]);
    train.y.push_back((v[1] + v[2] + v[3]) / 3);
    for (int p = 0; p < 3; ++p)
      if (std::isfinite(v[9 + p])) {
        validation[p].x.push_back(v[0]);
        validation[p].y.push_back(v[9 + p]);
      }
  }
  if (train.x.empty()) return;
  double sum = 0;
  for (size_t i = 0; i < train.y.size(); ++i) {
    sum += train.y[i] - (i >= 20 ? train.y[i - 20] : 0);
    average.x.push_back(train.x[i]);
    average.y.push_back(sum / double(std::min<size_t>(i + 1, 20)));
  }
  chart.series = {train, average};
  for (auto& v : validation) chart.series.push_back(std::move(v));
  const double base[] = {baseline.face, baseline.body, baseline.hands};
  for (int p = 0; p < 3; ++p)
    chart.lines.push_back({std::string("mean pose ") + parts[p], colours[p], base[p]});
  render::write_chart(path, chart);
}

void run(TrainArgs& args) {
  io::check_output_path(args.out, "--out");
  if (args.log.empty()) args.log = std::filesystem::path(args.out).replace_extension(".loss.csv");
  io::check_output_path(args.log, "--log");
  if (args.plot.empty()) args.plot = std::filesystem::path(args.log).replace_extension(".png");
  io::check_output_path(args.plot, "--plot");
  if (!args.best.empty()) io::check_output_path(args.best, "--best");
  if (args.resume && !std::filesystem::exists(args.out))
    throw InputError(args.out.string() + ": --resume needs the checkpoint of the run to continue");
  args.options.gan = !args.no_gan;
  // From the start: a signal while the data loads still ends with a checkpoint.
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  body::Model model =
      args.model.empty() ? body::load_procedural_model() : body::load_model(args.model);
  speaker::DatasetOptions data_options;
  data_options.seed = uint32_t(args.options.seed);
  data_options.validation_fraction = args.options.validation_fraction;
  if (args.translation) data_options.posture = speaker::Posture::Standing;
  if (args.no_translation) data_options.posture = speaker::Posture::Seated;
  speaker::Dataset data = speaker::Dataset::load(args.data, model, data_options);
  std::printf("dataset: %s\n", data.summary().c_str());
  std::fflush(stdout);

  Device device;
  nn::Trainer trainer(device, data, args.options);
  std::vector<std::string> rows;
  if (args.resume) {
    trainer.resume(io::read_safetensors(args.out), args.out.string());
    rows = earlier_rows(args.log, trainer.steps_done());
    std::printf("resumed at step %lld\n", static_cast<long long>(trainer.steps_done()));
  }
  nn::ValidationL1 baseline = trainer.mean_pose_baseline();
  std::printf("validation mean-pose baseline L1: face %.4f, body %.4f, hands %.4f (%zu windows)\n",
              baseline.face, baseline.body, baseline.hands, baseline.windows);
  std::fflush(stdout);

  const bool terminal = ::isatty(STDOUT_FILENO);
  using Clock = std::chrono::steady_clock;
  const auto begin = Clock::now();
  auto last = begin;
  int64_t last_step = trainer.steps_done();
  nn::Dr2Losses losses;
  // The best of this invocation: a resumed run starts its search afresh.
  nn::BestCheckpoint best;
  while (trainer.steps_done() < args.steps && !g_stop_signal) {
    double elapsed = std::chrono::duration<double>(Clock::now() - begin).count();
    if (args.minutes > 0 && elapsed > 60 * args.minutes) break;
    losses = trainer.step();
    int64_t s = trainer.steps_done();
    bool validate = s % args.validate_every == 0 || s == args.steps;
    double rate = 0;
    if (validate || terminal) {
      double dt = std::chrono::duration<double>(Clock::now() - last).count();
      rate = dt > 0 ? double(s - last_step) * args.options.batch / dt : 0;
    }
    if (validate) {
      nn::ValidationL1 v = trainer.validate();
      if (!args.best.empty() && best.offer(v, trainer.steps_done())) trainer.save(args.best);
      rows.push_back(csv_row(s, losses, &v, rate));
      std::printf(
          "%sstep %lld: train L1 face %.4f body %.4f hands %.4f, validation L1 face %.4f "
          "body %.4f hands %.4f, liveliness %.2f, jitter %.2f, %.1f windows/s\n",
          terminal ? "\r" : "", static_cast<long long>(s), losses.face, losses.body, losses.hands,
          v.face, v.body, v.hands, v.liveliness, v.jitter, rate);
      std::fflush(stdout);  // a log file follows the run, not its end
      last = Clock::now();
      last_step = s;
    } else {
      rows.push_back(csv_row(s, losses, nullptr, 0));
      if (terminal) {
        std::printf("\rstep %lld/%lld  L1 %.4f  velocity %.4f  %.1f windows/s   ",
                    static_cast<long long>(s), static_cast<long long>(args.steps),
                    (losses.face + losses.body + losses.hands) / 3, losses.velocity, rate);
        std::fflush(stdout);
      }
    }
    if (s % args.checkpoint_every == 0) {
      trainer.save(args.out);
      write_log(args.log, rows);
    }
  }
  trainer.save(args.out);
  write_log(args.log, rows);
  write_plot(args.plot, rows, baseline);
  double seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  std::printf(
      "%s%s: %lld steps of %u windows in %.1f s%s; loss curve %s and %s; device memory %.1f MB\n",
      terminal ? "\n" : "", args.out.string().c_str(), static_cast<long long>(trainer.steps_done()),
      args.options.batch, seconds, g_stop_signal ? " (interrupted: checkpoint written)" : "",
      args.log.string().c_str(), args.plot.string().c_str(), double(trainer.device_bytes()) / 1e6);
  if (best.step() >= 0) {
    const nn::ValidationL1& v = best.validation();
    std::printf(
        "best checkpoint at step %lld: %s (validation L1 %.4f, mean of parts; liveliness %.2f, "
        "jitter %.2f%s)\n",
        static_cast<long long>(best.step()), args.best.string().c_str(), v.mean(), v.liveliness,
        v.jitter, v.wanted() ? "" : "; no validation was both lively and smooth enough");
  }
}

}  // namespace

void add_train(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand("train", "Train the audio2gestures network on a speaker folder");
  cmd->add_option("--data", args->data, "Speaker folder: NAME.wav + NAME.npz pairs")->required();
  cmd->add_option("--out", args->out, "Checkpoint .safetensors (written atomically)")->required();
  cmd->add_option("--model", args->model, "SMPL-X body model .npz (default: the procedural one)");
  cmd->add_option("--steps", args->steps, "Total training steps")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--minutes", args->minutes, "Stop after this much time (checkpoint written)")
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
  cmd->add_option("--width", args->options.width, "Network width (256: DESIGN.md's table)")
      ->check(CLI::Range(8, 1024))
      ->capture_default_str();
  cmd->add_flag("--no-gan", args->no_gan, "Reconstruction only: no discriminator");
  nn::Dr2Options& w = args->options.losses;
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
                  "Also keep the checkpoint of the lowest validation L1 here (early stopping for "
                  "small speakers)");
  cmd->callback([args] { run(*args); });
}

}  // namespace vkg::cli
