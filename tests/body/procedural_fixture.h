#pragma once
// The procedural model, generated once per test binary: its arrays, its file (deflated,
// in a per-process temporary folder) and the model loaded from that file.
#include <filesystem>

#include "body/model.h"
#include "body/procedural.h"

namespace vkg::testing_support {

std::filesystem::path scratch_dir();
const body::NpzMembers& procedural_arrays();
const std::filesystem::path& procedural_model_file();
const body::Model& procedural_model();

}  // namespace vkg::testing_support
