// vkgesture make-model: writes the procedural SMPL-X-layout body model (body/procedural.h).
#include <cstdio>
#include <filesystem>
#include <string>

#include "body/model.h"
#include "body/procedural.h"
#include "io/npz.h"
#include "io/outputs.h"
#include "tools/commands.h"

namespace vkg::cli {

void add_make_model(CLI::App& app) {
  auto* cmd = app.add_subcommand("make-model", "Write the procedural SMPL-X-layout body model");
  struct Options {
    std::string out;
    uint32_t seed = 0;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("--out", options->out, "Destination .npz")->required();
  cmd->add_option("--seed", options->seed, "Seed of the random bases (shape fields, hand PCA)");
  cmd->callback([options] {
    io::Outputs outputs;
    io::AtomicFile& file = outputs.add(options->out, "--out");
    io::write_npz(file, body::procedural_model_arrays(options->seed));
    // Reading it back before it replaces anything proves it loads through the ordinary loader.
    body::Model model = body::load_model(file.temp_path());
    outputs.commit();
    std::printf("wrote %s: %d vertices, %d faces, %d joints, %.1f MB\n", options->out.c_str(),
                model.num_vertices, model.num_faces(), body::kJoints,
                double(std::filesystem::file_size(options->out)) / 1e6);
  });
}

}  // namespace vkg::cli
