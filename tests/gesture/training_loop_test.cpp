// The training loop `train` and the demo share: which steps are validated, when the loop stops
// (step limit, stop request), the checkpoint hook, the best checkpoint saved; and the CSV log
// it feeds, continued by a resumed run.
#include "gesture/training_loop.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gesture/training_log.h"
#include "io/safetensors.h"
#include "tests/body/procedural_fixture.h"
#include "tests/common/test_device.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::gesture {
namespace {

using testing_support::procedural_model;

const speaker::Dataset& dataset() {
  static const speaker::Dataset data = [] {
    auto dir = speaker::testing::fresh_dir("training_loop");
    for (uint32_t i = 0; i < 3; ++i) {
      speaker::testing::ClipSpec spec;
      spec.seed = 90 + i;
      spec.frames = 160;
      speaker::testing::write_clip(dir, "clip" + std::to_string(i), procedural_model(), spec);
    }
    return speaker::Dataset::load(dir, procedural_model(), {.validation_fraction = 0.34});
  }();
  return data;
}

TrainOptions small() {
  TrainOptions options;
  options.width = 8;
  options.batch = 2;
  options.gan = false;
  return options;
}

struct Observed {
  std::vector<int64_t> steps, validated, checkpoints;
};

Observed train(const TrainingLimits& limits, int64_t stop_after = 0,
               const std::filesystem::path& best_path = {}) {
  Trainer trainer(testing_support::device(), dataset(), procedural_model(), small());
  BestCheckpoint best;
  Observed r;
  TrainingHooks hooks;
  hooks.on_step = [&](const TrainingRecord& record) {
    r.steps.push_back(record.step);
    if (record.validation) {
      r.validated.push_back(record.step);
      EXPECT_GT(record.validation->clips, 0u);
      EXPECT_GT(record.windows_per_second, 0);
    }
  };
  hooks.on_checkpoint = [&](int64_t step) { r.checkpoints.push_back(step); };
  hooks.stop = [&] { return stop_after > 0 && trainer.steps_done() >= stop_after; };
  run_training(trainer, limits, best, best_path, hooks);
  EXPECT_EQ(best.step() >= 0, !r.validated.empty());
  return r;
}

using Steps = std::vector<int64_t>;

TEST(TrainingLoop, ValidatesEveryNStepsAndTheLastOne) {
  const Observed r = train({.steps = 5, .validate_every = 2, .checkpoint_every = 2});
  EXPECT_EQ(r.steps, (Steps{1, 2, 3, 4, 5}));
  EXPECT_EQ(r.validated, (Steps{2, 4, 5}));
  EXPECT_EQ(r.checkpoints, (Steps{2, 4}));
}

TEST(TrainingLoop, ValidatesTheFirstStepWhenAsked) {
  const Observed r = train({.steps = 3, .validate_every = 2, .validate_first = true});
  EXPECT_EQ(r.validated, (Steps{1, 2, 3}));
}

TEST(TrainingLoop, NoIntervalValidatesOnlyTheLastStep) {
  const Observed r = train({.steps = 3, .validate_every = 0});
  EXPECT_EQ(r.validated, (Steps{3}));
}

TEST(TrainingLoop, AStopRequestEndsAfterTheStepWithoutAFinalValidation) {
  const Observed r = train({.steps = 10, .validate_every = 2}, 3);
  EXPECT_EQ(r.steps, (Steps{1, 2, 3}));
  EXPECT_EQ(r.validated, (Steps{2}));
}

TEST(TrainingLoop, ATimeBoxStillValidatesTheLastStep) {
  // A box far shorter than a step: it opens at the end of the first step and closes within
  // the next, whose validation is then the last.
  const Observed r = train({.minutes = 1e-9, .validate_every = 100});
  ASSERT_FALSE(r.steps.empty());
  EXPECT_LE(r.steps.size(), 2u);
  EXPECT_EQ(r.validated, (Steps{r.steps.back()}));
}

TEST(TrainingLoop, SavesTheBestCheckpointWhereAsked) {
  const auto path = speaker::testing::fresh_dir("training_loop_best") / "best.safetensors";
  train({.steps = 2, .validate_every = 1}, 0, path);
  const io::SafeTensors file = io::read_safetensors(path);
  EXPECT_FALSE(file.metadata.at("vkgesture.step").empty());
}

TEST(TrainingLog, RowsPerStepAndAResumedRunContinuesThem) {
  TrainingLog log;
  TrainingRecord a{.step = 1, .losses = {.face = 0.5, .body = 0.25, .hands = 0.125}};
  TrainingRecord b = a;
  b.step = 2;
  b.validation = ValidationL1{.face = 1, .body = 2, .hands = 3};
  b.windows_per_second = 12.5;
  log.add(a);
  log.add(b);
  EXPECT_EQ(log.rows()[0],
            "1,0.500000,0.250000,0.125000,0.000000,0.000000,0.000000,0.000000,"
            "0.000000,,,,0.00");
  EXPECT_EQ(log.rows()[1],
            "2,0.500000,0.250000,0.125000,0.000000,0.000000,0.000000,0.000000,"
            "0.000000,1.000000,2.000000,3.000000,12.50");
  const auto path = speaker::testing::fresh_dir("training_log") / "run.loss.csv";
  {
    std::ofstream out(path);
    log.write(out);
    out << "not a row\n";
  }
  const TrainingLog resumed = TrainingLog::continued(path, 1);
  ASSERT_EQ(resumed.rows().size(), 1u);
  EXPECT_EQ(resumed.rows()[0], log.rows()[0]);
  EXPECT_EQ(TrainingLog::continued(path, 5).rows(), log.rows());
  EXPECT_TRUE(TrainingLog::continued(path.string() + ".absent", 5).rows().empty());
  std::ostringstream text;
  log.write(text);
  EXPECT_EQ(text.str().substr(0, text.str().find('\n')), TrainingLog::kHeader);
}

}  // namespace
}  // namespace vkg::gesture
