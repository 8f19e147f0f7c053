// vkgesture evaluate: generated motion against reference motion (speaker/evaluation.h), one
// table with the mean-pose and other-clip baselines beside it, or JSON for scripts.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "body/model.h"
#include "body/procedural.h"
#include "speaker/evaluation.h"
#include "tools/commands.h"

namespace vkg::cli {

void add_evaluate(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "evaluate", "Metrics of generated motion against reference motion, with baselines");
  struct Options {
    std::string reference, audio, model;
    std::vector<std::string> motions;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--reference", o->reference, "Reference motion .npz, or a folder of NAME.npz")
      ->required();
  cmd->add_option("--motion", o->motions,
                  "Generated motion (.npz or folder with the reference's names); repeat for "
                  "several seeds of the same audio (pairwise diversity)")
      ->required();
  cmd->add_option("--audio", o->audio, "Speech .wav, or a folder of NAME.wav: beat and jaw rows");
  cmd->add_option("--model", o->model, "Body model .npz (default: the procedural model)");
  cmd->add_flag("--json", o->json, "Print JSON instead of the table");
  cmd->callback([o] {
    speaker::EvaluationPaths paths{o->reference, {}, o->audio};
    for (const std::string& m : o->motions) paths.motions.emplace_back(m);
    const body::Model model =
        o->model.empty() ? body::load_procedural_model() : body::load_model(o->model);
    const speaker::EvaluationTable table =
        speaker::evaluate(speaker::read_evaluation_clips(paths), model);
    std::fputs((o->json ? table.json() + "\n" : table.text()).c_str(), stdout);
  });
}

}  // namespace vkg::cli
