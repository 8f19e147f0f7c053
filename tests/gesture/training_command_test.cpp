// `vkgesture train` and `vkgesture generate` on a tiny synthetic speaker, through the
// command line only: a resumed run equals an uninterrupted one byte for byte, the checkpoint
// carries what PyTorch and a resumed run need, SIGTERM leaves a usable checkpoint, generation
// gives exactly the audio's frames and is reproducible, and bad checkpoints are named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "audio/clock.h"
#include "audio/decode.h"
#include "io/atomic_file.h"
#include "io/npy.h"
#include "io/npz.h"
#include "io/safetensors.h"

namespace vkg {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path& dir() {
  static const std::filesystem::path d = [] {
    auto p =
        std::filesystem::temp_directory_path() / ("vkg_training_" + std::to_string(::getpid()));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
  }();
  return d;
}

struct Result {
  int status;
  std::string err;
};

Result run(const std::string& args, const std::string& out = "/dev/null") {
  auto err = dir() / "stderr.txt";
  std::string command = "cd " + dir().string() + " && " + VKGESTURE_BINARY + " " + args + " > " +
                        out + " 2> " + err.string();
  int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, io::read_file(err)};
}

const std::string kTrain = "train --data speaker --batch 2 --width 16 --validate-every 3 ";

// A checkpoint of one step, which the cases that only read a checkpoint (or craft one from
// it) share: each train process pays for the device, the validation layer and its pipelines.
const std::string kOneStep = "one_step.safetensors";

class TrainingCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Result r = run("make-speaker --out speaker --minutes 0.4 --seed 5");
    ASSERT_EQ(r.status, 0) << r.err;
    r = run(kTrain + "--steps 1 --out " + kOneStep);
    ASSERT_EQ(r.status, 0) << r.err;
  }
};

int64_t scalar_i64(const io::SafeTensors& f, const std::string& name) {
  int64_t v = 0;
  std::memcpy(&v, f.at(name, "checkpoint").data.data(), 8);
  return v;
}

TEST_F(TrainingCommand, ResumingEqualsAnUninterruptedRun) {
  ASSERT_EQ(run(kTrain + "--steps 6 --out straight.safetensors").status, 0);
  ASSERT_EQ(run(kTrain + "--steps 3 --out resumed.safetensors").status, 0);
  Result r = run(kTrain + "--steps 6 --out resumed.safetensors --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(io::read_file(dir() / "straight.safetensors"),
            io::read_file(dir() / "resumed.safetensors"));

  io::SafeTensors f = io::read_safetensors(dir() / "straight.safetensors");
  EXPECT_EQ(f.metadata.at("format"), "pt");
  EXPECT_EQ(f.metadata.at("vkgesture.step"), "6");
  for (const char* key : {"vkgesture.config", "vkgesture.speaker", "vkgesture.initial_poses"})
    EXPECT_TRUE(f.metadata.count(key)) << key;
  // PyTorch's counters: the generator's BatchNorms ran twice a step, the discriminator's thrice.
  EXPECT_EQ(scalar_i64(f, "audio.c1.bn.num_batches_tracked"), 12);
  EXPECT_EQ(scalar_i64(f, "disc.c1.bn.num_batches_tracked"), 18);
  EXPECT_EQ(scalar_i64(f, "optim.generator.step"), 6);
  EXPECT_EQ(f.at("audio.unet.up.2.conv.weight", "checkpoint").shape,
            (std::vector<size_t>{32, 16, 4}));
  EXPECT_EQ(f.at("optim.generator.m", "checkpoint").dtype, "F32");
  // The loss curve has a row per step.
  std::string csv = io::read_file(dir() / "straight.loss.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  const std::string png = io::read_file(dir() / "straight.loss.png");
  EXPECT_EQ(png.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_GT(png.size(), 10000u);  // axes, a legend and curves, not an empty canvas
}

TEST_F(TrainingCommand, GenerationHasTheAudiosFramesAndRepeats) {
  const auto wav = dir() / "speaker" / "clip_000.wav";
  for (const char* out : {"m1.npz", "m2.npz"}) {
    Result r = run("generate --weights " + kOneStep + " --audio " + wav.string() +
                   " --seed 3 --out " + out);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(io::read_file(dir() / "m1.npz"), io::read_file(dir() / "m2.npz"));
  audio::Audio a = audio::decode(wav);
  int64_t frames = audio::Clock(30, a.sample_rate, int64_t(a.samples.size())).frames();
  io::NpzReader motion(dir() / "m1.npz");
  EXPECT_EQ(motion.read("poses").shape, (std::vector<size_t>{size_t(frames), 165}));
  EXPECT_EQ(motion.read("expressions").shape[0], size_t(frames));
  EXPECT_TRUE(motion.contains("gender"));
}

TEST_F(TrainingCommand, EvaluatesItsValidationClipsAgainstTheBaselines) {
  Result r = run("evaluate --weights " + kOneStep + " --data speaker --sets 2 --json", "eval.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json table = nlohmann::json::parse(io::read_file(dir() / "eval.json"));
  EXPECT_GE(table.at("clips").get<int>(), 1);
  const nlohmann::json& metrics = table.at("metrics");
  for (const char* key :
       {"l1_body", "l1_pose", "l1div", "beat_consistency", "beat_consistency_stressed",
        "jaw_loudness", "seam_change", "seam_change_unsmoothed", "seams_visible", "pairwise_l1"}) {
    ASSERT_TRUE(metrics.contains(key)) << key;
    EXPECT_TRUE(metrics.at(key).at("generated").is_number()) << key;
  }
  EXPECT_TRUE(metrics.at("l1_body").at("mean pose").is_number());
  // Both ways the seams are measured against the same stretches inside windows (a 1-step
  // network barely differs between windows, so which way has the larger joint is not fixed
  // here; network_test checks Eq. 2 itself exactly).
  for (const char* key : {"seams_visible", "seams_visible_unsmoothed"}) {
    const double visible = metrics.at(key).at("generated").get<double>();
    EXPECT_GE(visible, 0.0) << key;
    EXPECT_LE(visible, 1.0) << key;
  }
  EXPECT_GT(metrics.at("within_change").at("generated").get<double>(), 0.0);
  ASSERT_TRUE(table.contains("verdict"));
  EXPECT_EQ(table.at("verdict").size(), 5u);

  r = run("evaluate --weights " + kOneStep);
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("--data"));
  r = run("evaluate --weights " + kOneStep + " --data speaker --reference speaker");
  EXPECT_NE(r.status, 0);
}

TEST_F(TrainingCommand, KeepsTheCheckpointUsersWant) {
  Result r = run(kTrain + "--steps 6 --out last.safetensors --best best.safetensors", "best.log");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string log = io::read_file(dir() / "best.log");
  // Validation after steps 3 and 6; gesture::BestCheckpoint's order: lively (>= 0.7) and smooth
  // (jitter <= 1.5) by the lower mean L1, then smooth by the higher liveliness, then the
  // lower mean L1; a tie keeps the first. Above another clip's motion's L1 a checkpoint is
  // neither lively nor smooth.
  const size_t gate_at = log.find("validation another clip's motion L1:");
  ASSERT_NE(gate_at, std::string::npos) << log;
  double gate = 0;
  ASSERT_EQ(std::sscanf(log.c_str() + log.find("(mean ", gate_at), "(mean %lf", &gate), 1);
  std::vector<double> means, lively;
  std::vector<int> rank;
  for (size_t at = log.find(", validation L1"); at != std::string::npos;
       at = log.find(", validation L1", at + 1)) {
    double face = 0, body = 0, hands = 0, liveliness = 0, jitter = 0;
    ASSERT_EQ(std::sscanf(log.c_str() + at,
                          ", validation L1 face %lf body %lf hands %lf, liveliness %lf, jitter %lf",
                          &face, &body, &hands, &liveliness, &jitter),
              5);
    means.push_back((face + body + hands) / 3);
    lively.push_back(liveliness);
    rank.push_back(means.back() > gate || jitter > 1.5 ? 0 : liveliness >= 0.7 ? 2 : 1);
  }
  ASSERT_EQ(means.size(), 2u) << log;
  // The log prints 4 digits; the choice is made on the full values, so equal printed values
  // only say the two were within rounding.
  const bool tie =
      rank[0] == rank[1] && (rank[0] == 1 ? lively[0] == lively[1] : means[0] == means[1]);
  if (tie) GTEST_SKIP() << "the two validations are equal as printed: " << log;
  const bool first = rank[0] != rank[1] ? rank[0] > rank[1]
                     : rank[0] == 1     ? lively[0] > lively[1]
                                        : means[0] < means[1];
  const std::string best_step = first ? "3" : "6";
  const io::SafeTensors best = io::read_safetensors(dir() / "best.safetensors");
  EXPECT_EQ(best.metadata.at("vkgesture.step"), best_step);
  EXPECT_THAT(log, HasSubstr("at step " + best_step + ": best.safetensors"));
}

TEST_F(TrainingCommand, AStandingSpeakerGetsTranslation) {
  ASSERT_EQ(run("make-speaker --out standing --minutes 0.4 --seed 6 --standing").status, 0);
  const std::string train = "train --data standing --batch 2 --width 16 --steps 2 ";
  ASSERT_EQ(run(train + "--out standing.safetensors").status, 0);
  ASSERT_EQ(run(train + "--no-translation --out forced_seated.safetensors").status, 0);
  ASSERT_EQ(run("train --data speaker --batch 2 --width 16 --steps 2 --translation "
                "--out forced_standing.safetensors")
                .status,
            0);
  auto outputs = [](const char* file) {
    return io::read_safetensors(dir() / file).at("body.c3.weight", file).shape[0];
  };
  EXPECT_EQ(outputs("standing.safetensors"), 38u);  // found from the pelvis's motion
  EXPECT_EQ(outputs("forced_seated.safetensors"), 35u);
  EXPECT_EQ(outputs("forced_standing.safetensors"), 38u);

  Result r =
      run("generate --weights standing.safetensors --audio standing/clip_000.wav --out "
          "standing_motion.npz");
  ASSERT_EQ(r.status, 0) << r.err;
  io::NpzReader motion(dir() / "standing_motion.npz");
  const std::vector<float> trans = io::to_float(motion.read("trans"), "trans");
  ASSERT_GE(trans.size(), 6u);
  float range = 0;
  for (size_t i = 3; i < trans.size(); ++i)
    range = std::max(range, std::abs(trans[i] - trans[i % 3]));
  EXPECT_GT(range, 0.0f) << "the generated translation does not move";
  r = run(train + "--translation --no-translation --out both.safetensors");
  EXPECT_NE(r.status, 0);
}

TEST_F(TrainingCommand, SigtermLeavesACheckpointThatGenerates) {
  std::string command =
      "cd " + dir().string() + " && (" + VKGESTURE_BINARY + " " + kTrain +
      "--steps 100000 --out stopped.safetensors > stopped.log 2>&1 & pid=$!; "
      "for i in $(seq 600); do grep -q '^step ' stopped.log && break; sleep 0.2; done; "
      "kill -TERM $pid; wait $pid)";
  int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "train died of the signal instead of handling it";
  // 128 + SIGTERM, as if killed, so that `train && speak` does not go on with a half-trained
  // model; the checkpoint is written all the same.
  EXPECT_EQ(WEXITSTATUS(status), 143) << io::read_file(dir() / "stopped.log");
  EXPECT_THAT(io::read_file(dir() / "stopped.log"), HasSubstr("interrupted: checkpoint written"));
  EXPECT_THAT(io::read_file(dir() / "stopped.log"), HasSubstr("error: SIGTERM: training stopped"));
  for (const auto& entry : std::filesystem::directory_iterator(dir()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  Result r = run("generate --weights stopped.safetensors --audio speaker/clip_001.wav --out s.npz");
  EXPECT_EQ(r.status, 0) << r.err;
}

// A crafted step count would index the batch buffers with step % 2 < 0 (a crash at -5).
TEST_F(TrainingCommand, ACraftedStepCountIsRefused) {
  io::SafeTensors f = io::read_safetensors(dir() / kOneStep);
  for (const char* step : {"-5", "-1", "2", "1e3", "99999999999999999999"}) {
    f.metadata["vkgesture.step"] = step;
    io::write_safetensors(dir() / "crafted_step.safetensors", f);
    Result r = run(kTrain + "--steps 3 --out crafted_step.safetensors --resume");
    EXPECT_EQ(r.status, 2) << step << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("crafted_step.safetensors: __metadata__ 'vkgesture.step' is "))
        << step;
  }
  // Refused before the device is made: not a single device allocation (the first one fails
  // under VKG_FAULT=alloc@1) is reached.
  ::setenv("VKG_FAULT", "alloc@1", 1);
  Result early = run(kTrain + "--steps 3 --out crafted_step.safetensors --resume");
  ::unsetenv("VKG_FAULT");
  EXPECT_EQ(early.status, 2) << early.err;
  EXPECT_THAT(early.err, HasSubstr("crafted_step.safetensors: __metadata__ 'vkgesture.step' is "));
  f.metadata["vkgesture.config"] = R"({"batch": -3})";
  io::write_safetensors(dir() / "crafted_step.safetensors", f);
  Result r = run(kTrain + "--steps 3 --out crafted_step.safetensors --resume");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("'vkgesture.config' 'batch' is -3; expected a count from 1"));
}

TEST_F(TrainingCommand, ANegativeRunningVarianceIsRefused) {
  io::SafeTensors f = io::read_safetensors(dir() / kOneStep);
  for (io::SafeTensor& t : f.tensors)
    if (t.name == "audio.c1.bn.running_var") {
      const float minus_one = -1;
      std::memcpy(t.data.data() + 4, &minus_one, 4);
    }
  io::write_safetensors(dir() / "negative_var.safetensors", f);
  Result r =
      run("generate --weights negative_var.safetensors --audio speaker/clip_000.wav --out "
          "var.npz");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("negative_var.safetensors: tensor 'audio.c1.bn.running_var' "
                               "element 1 = -1"));
  EXPECT_FALSE(std::filesystem::exists(dir() / "var.npz"));
}

// --resume continues one run: an option given that differs from the checkpoint's is refused
// by name, one not given is the checkpoint's, and other speaker data is refused.
TEST_F(TrainingCommand, ResumingTakesOnlyItsOwnRun) {
  ASSERT_EQ(run(kTrain + "--steps 4 --lr 2e-4 --seed 7 --out own_straight.safetensors").status, 0);
  ASSERT_EQ(run(kTrain + "--steps 2 --lr 2e-4 --seed 7 --out own.safetensors").status, 0);
  const std::string before = io::read_file(dir() / "own.safetensors");
  const std::string resume =
      "train --data speaker --width 16 --validate-every 3 --steps 4 "
      "--out own.safetensors --resume ";
  for (const char* options : {"--batch 2 --lr 2e-4 --seed 8", "--batch 2 --lr 1e-4 --seed 7",
                              "--batch 3 --lr 2e-4 --seed 7", "--batch 2 --seed 7 --w-l1 2",
                              "--batch 2 --seed 7 --no-gan"}) {
    Result r = run(resume + options);
    EXPECT_EQ(r.status, 2) << options << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("--resume continues a run with its own options")) << options;
  }
  EXPECT_THAT(run(resume + "--batch 2 --lr 1e-4").err,
              HasSubstr("error: --lr 0.0001: the run in own.safetensors was trained with --lr "
                        "0.0002; --resume continues a run with its own options"));
  EXPECT_EQ(io::read_file(dir() / "own.safetensors"), before);

  ASSERT_EQ(run("make-speaker --out other_speaker --minutes 0.4 --seed 6").status, 0);
  Result r =
      run("train --data other_speaker --batch 2 --width 16 --validate-every 3 --steps 4 "
          "--out own.safetensors --resume");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--data other_speaker: not the speaker data of the run"));

  // Without --lr and --seed: the checkpoint's, said, and the run continues exactly.
  const std::string log = (dir() / "own_resume.txt").string();
  r = run(kTrain + "--steps 4 --out own.safetensors --resume", log);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(io::read_file(log),
              HasSubstr("resuming with the checkpoint's --seed 7, --lr 0.0002"));
  EXPECT_EQ(io::read_file(dir() / "own.safetensors"),
            io::read_file(dir() / "own_straight.safetensors"));
}

// train's outputs, the defaults derived from --out included, against its data and each other.
TEST_F(TrainingCommand, OutputsNeverReplaceTheDataOrEachOther) {
  const std::string clip = io::read_file(dir() / "speaker" / "clip_000.npz");
  struct Case {
    std::string args, error;
  };
  for (const Case& c : std::vector<Case>{
           {"--out o.safetensors --log speaker/clip_000.npz",
            "--log speaker/clip_000.npz: is inside speaker"},
           {"--out speaker/clip_000.npz", "--out speaker/clip_000.npz: is inside speaker"},
           {"--out o.safetensors --plot o.safetensors",
            "--plot o.safetensors: is also the output of --out"},
           {"--out o.safetensors --log o.loss.png",
            "--plot o.loss.png: is also the output of --log"}}) {
    Result r = run(kTrain + "--steps 1 " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.error)) << c.args;
  }
  EXPECT_EQ(io::read_file(dir() / "speaker" / "clip_000.npz"), clip);
  EXPECT_FALSE(std::filesystem::exists(dir() / "o.safetensors"));
}

// A run killed by SIGKILL mid-write leaves its temporary checkpoint; the next run removes it,
// and never one of a writer still running.
TEST_F(TrainingCommand, TheTemporaryFilesOfAKilledRunAreRemoved) {
  const auto gone = dir() / ".stale.safetensors.tmp-999999999-5eed";
  const auto alive = dir() / (".stale.safetensors.tmp-" + std::to_string(::getpid()) + "-5eed");
  std::ofstream(gone) << "partial";
  std::ofstream(alive) << "being written";
  ASSERT_EQ(run(kTrain + "--steps 1 --out stale.safetensors").status, 0);
  EXPECT_FALSE(std::filesystem::exists(gone));
  EXPECT_TRUE(std::filesystem::exists(alive));
  std::filesystem::remove(alive);
}

TEST_F(TrainingCommand, CheckpointsWithoutTrainingStateAreNamed) {
  io::SafeTensors f = io::read_safetensors(dir() / kOneStep);
  io::SafeTensors bare;
  for (const auto& t : f.tensors)
    if (!t.name.starts_with("disc.") && !t.name.starts_with("optim.")) bare.tensors.push_back(t);
  io::write_safetensors(dir() / "bare.safetensors", bare);

  Result r = run("generate --weights bare.safetensors --audio speaker/clip_000.wav --out x.npz");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("bare.safetensors: no __metadata__ 'vkgesture.speaker'"));
  EXPECT_FALSE(std::filesystem::exists(dir() / "x.npz"));

  std::filesystem::copy_file(dir() / "bare.safetensors", dir() / "resume_bare.safetensors");
  r = run(kTrain + "--steps 3 --out resume_bare.safetensors --resume");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("resume_bare.safetensors: no __metadata__ 'vkgesture.config'"));

  r = run(kTrain + "--steps 3 --out absent.safetensors --resume");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--resume needs the checkpoint"));
}

}  // namespace
}  // namespace vkg
