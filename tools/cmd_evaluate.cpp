// vkgesture evaluate: generated motion against reference motion (metrics/evaluation.h), one
// table with the mean-pose and other-clip baselines beside it, or JSON for scripts. With
// --weights and --data, the checkpoint generates the motion itself for the validation clips
// of its training folder (gesture/model_evaluation.h). The verdict lines (metrics/verdict.h)
// follow, the reference taken as the truth.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "body/model.h"
#include "body/procedural.h"
#include "gesture/gesture_model.h"
#include "gesture/model_evaluation.h"
#include "io/error.h"
#include "metrics/evaluation.h"
#include "metrics/verdict.h"
#include "runtime/device.h"
#include "tools/commands.h"

namespace vkg::cli {

void add_evaluate(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "evaluate", "Metrics of generated motion against reference motion, with baselines");
  struct Options {
    std::string reference, audio, model, weights, data;
    std::vector<std::string> motions;
    uint32_t sets = 1;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* reference = cmd->add_option("--reference", o->reference,
                                    "Reference motion .npz, or a folder of NAME.npz");
  auto* motion = cmd->add_option(
      "--motion", o->motions,
      "Generated motion (.npz or folder with the reference's names); repeat for several seeds "
      "of the same audio (pairwise diversity)");
  auto* audio = cmd->add_option("--audio", o->audio,
                                "Speech .wav, or a folder of NAME.wav: beat and jaw rows");
  auto* weights = cmd->add_option(
      "--weights", o->weights,
      "Checkpoint from train: generate for the validation clips of --data and score them");
  auto* data = cmd->add_option("--data", o->data, "The speaker folder the checkpoint trained on");
  auto* sets = cmd->add_option("--sets", o->sets,
                               "With --weights: generated sets (set k > 0 starts from training "
                               "frame k - 1: the pairwise-diversity row)")
                   ->check(CLI::Range(1, 64))
                   ->capture_default_str();
  cmd->add_option("--model", o->model, "Body model .npz (default: the procedural model)");
  cmd->add_flag("--json", o->json, "Print JSON instead of the table");
  weights->needs(data)->excludes(reference)->excludes(motion)->excludes(audio);
  data->needs(weights);
  sets->needs(weights);
  reference->needs(motion);
  motion->needs(reference);
  cmd->callback([o] {
    if (o->weights.empty() && o->reference.empty())
      throw InputError("evaluate needs --reference and --motion, or --weights and --data");
    const body::Model model =
        o->model.empty() ? body::load_procedural_model() : body::load_model(o->model);
    metrics::EvaluationTable table;
    if (!o->weights.empty()) {
      Device device;
      gesture::GestureModel gestures(device, o->weights);
      table = metrics::evaluate(gesture::generate_validation_clips(gestures, o->data, o->sets),
                                model, &gestures.speaker());
    } else {
      metrics::EvaluationPaths paths{o->reference, {}, o->audio};
      for (const std::string& m : o->motions) paths.motions.emplace_back(m);
      table = metrics::evaluate(metrics::read_evaluation_clips(paths), model);
    }
    const std::vector<metrics::VerdictLine> verdict = metrics::verdict(table);
    if (o->json) {
      nlohmann::json j = nlohmann::json::parse(table.json());
      for (const metrics::VerdictLine& line : verdict)
        j["verdict"].push_back({{"axis", line.axis}, {"pass", line.pass}, {"detail", line.detail}});
      std::fputs((j.dump(2) + "\n").c_str(), stdout);
      return;
    }
    std::string text =
        table.text() + "verdict against the reference: " + metrics::verdict_summary(verdict) + "\n";
    for (const metrics::VerdictLine& line : verdict) text += "  " + line.text() + "\n";
    std::fputs(text.c_str(), stdout);
  });
}

}  // namespace vkg::cli
