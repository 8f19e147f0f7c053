#include "tests/body/procedural_fixture.h"

#include <unistd.h>

namespace vkg::testing_support {

std::filesystem::path scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto d =
        std::filesystem::temp_directory_path() / ("vkg_body_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

const body::NpzMembers& procedural_arrays() {
  static const body::NpzMembers arrays = body::procedural_model_arrays(0);
  return arrays;
}

const std::filesystem::path& procedural_model_file() {
  static const std::filesystem::path path = [] {
    auto p = scratch_dir() / "procedural.npz";
    io::write_npz(p, procedural_arrays(), io::NpzCompression::Deflated);
    return p;
  }();
  return path;
}

const body::Model& procedural_model() {
  static const body::Model model = body::load_model(procedural_model_file());
  return model;
}

}  // namespace vkg::testing_support
