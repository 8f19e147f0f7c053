// io::Outputs, the check every command's outputs go through, on what it must take.
#include "io/outputs.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "io/error.h"

namespace vkg::io {
namespace {

// make-keypoints --scripted N --save-motion M (no --motion) must not die with "filesystem
// error: cannot make absolute path" comparing M with the empty --motion.
TEST(Outputs, AnOptionNotGivenIsNoInput) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("vkg_outputs_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "model.npz") << "model";
  Outputs outputs({dir / "model.npz", std::filesystem::path()});
  AtomicFile& saved = outputs.add(dir / "saved.npz", "--save-motion");
  std::ofstream(saved.temp_path()) << "motion";
  outputs.commit();
  EXPECT_TRUE(std::filesystem::exists(dir / "saved.npz"));
  Outputs again({dir / "model.npz", std::filesystem::path()});
  EXPECT_THROW(again.add(dir / "model.npz", "--out"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vkg::io
