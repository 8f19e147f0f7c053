// vkgesture demo: the whole pipeline on the built-in synthetic speaker (pipeline/demo.h),
// a progress line per stage and a summary naming the files.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "pipeline/demo.h"
#include "pipeline/demo_report.h"
#include "tools/commands.h"

namespace vkg::cli {

void add_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo", "The whole pipeline on a synthetic speaker: fit, train, speak held-out sentences");
  auto out = std::make_shared<std::string>("demo");
  auto quick = std::make_shared<bool>(false);
  cmd->add_option("--out", *out, "Folder for the videos, pictures and report")
      ->capture_default_str();
  cmd->add_flag("--quick", *quick,
                "A smaller speaker, shorter training, smaller videos (<= 2 min)");
  // Overrides of the settings' sizes, for trying the training budget without editing code.
  auto speaker_minutes = std::make_shared<double>(0), train_minutes = std::make_shared<double>(0);
  auto width = std::make_shared<uint32_t>(0);
  cmd->add_option("--speaker-minutes", *speaker_minutes, "Speech of the synthetic speaker")
      ->check(CLI::Range(0.2, 60.0));
  cmd->add_option("--train-minutes", *train_minutes, "The training's time box")
      ->check(CLI::Range(0.05, 600.0));
  auto train_steps = std::make_shared<int64_t>(0);
  cmd->add_option("--train-steps", *train_steps,
                  "Train this many steps instead of the time box: the same motion, bit for bit, "
                  "on any machine")
      ->check(CLI::Range(int64_t(1), int64_t(1) << 31));
  cmd->add_option("--width", *width, "Network width")->check(CLI::Range(8, 1024));
  auto seed = std::make_shared<int64_t>(-1);
  cmd->add_option("--seed", *seed,
                  "Another synthetic speaker and training run: the speaker's seed and the "
                  "training seed (default: speaker 3, training 0)")
      ->check(CLI::Range(int64_t(0), int64_t(1) << 31));
  cmd->callback([=] {
    pipeline::DemoSettings settings =
        *quick ? pipeline::DemoSettings::quick() : pipeline::DemoSettings::full();
    if (*speaker_minutes > 0) settings.speaker_minutes = *speaker_minutes;
    if (*train_minutes > 0) settings.train_minutes = *train_minutes;
    if (*train_steps > 0) settings.train_steps = *train_steps;
    if (*width > 0) settings.train.width = *width;
    if (*seed >= 0) settings.speaker_seed = settings.train.seed = uint64_t(*seed);
    std::printf("%s", settings.describe().c_str());
    std::fflush(stdout);
    const pipeline::DemoResult r = pipeline::run_demo(*out, settings, [](const std::string& line) {
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
    });
    std::printf("%s\ndemo done in %.1f s; open %s/index.html. Files:\n",
                pipeline::verdict_line(r).c_str(), r.total_seconds, out->c_str());
    for (const auto& f : r.files) std::printf("  %s\n", f.string().c_str());
  });
}

}  // namespace vkg::cli
