#include "io/npz.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "io/atomic_file.h"

namespace vkg::io {
namespace {

std::filesystem::path temp_dir() {
  auto dir =
      std::filesystem::temp_directory_path() / ("vkg_npz_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::pair<std::string, Array>> sample_members() {
  std::vector<float> a = {1, 2, 3, 4, 5, 6};
  std::vector<int32_t> b = {-1, 0, 7};
  std::vector<double> zeros(5000, 0.0);
  return {{"a", make_array(std::span<const float>(a), {2, 3})},
          {"b", make_array(std::span<const int32_t>(b), {3})},
          {"zeros", make_array(std::span<const double>(zeros), {50, 100})}};
}

void expect_sample(const NpzReader& npz) {
  EXPECT_EQ(npz.keys(), (std::vector<std::string>{"a", "b", "zeros"}));
  EXPECT_TRUE(npz.contains("b"));
  EXPECT_FALSE(npz.contains("c"));
  Array a = npz.read("a");
  EXPECT_EQ(a.shape, (std::vector<size_t>{2, 3}));
  EXPECT_EQ(to_float(a, "a"), (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(to_int(npz.read("b"), "b"), (std::vector<int64_t>{-1, 0, 7}));
  EXPECT_EQ(npz.read("zeros").size(), 5000u);
}

TEST(Npz, RoundTripDeflated) {
  auto path = temp_dir() / "deflated.npz";
  write_npz(path, sample_members(), NpzCompression::Deflated);
  expect_sample(NpzReader(path));
  // 40 kB of zeros compress to almost nothing.
  EXPECT_LT(std::filesystem::file_size(path), 5000u);
}

TEST(Npz, RoundTripStored) {
  auto path = temp_dir() / "stored.npz";
  write_npz(path, sample_members(), NpzCompression::Stored);
  expect_sample(NpzReader(path));
  EXPECT_GT(std::filesystem::file_size(path), 40000u);
}

TEST(Npz, MissingKeyNamesFileAndKey) {
  auto path = temp_dir() / "missing.npz";
  write_npz(path, sample_members());
  NpzReader npz(path);
  try {
    npz.read("nope");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.npz: missing key 'nope'"), std::string::npos);
  }
}

TEST(Npz, MissingFileAndNonZip) {
  EXPECT_THROW(NpzReader(temp_dir() / "absent.npz"), std::runtime_error);
  auto path = temp_dir() / "text.npz";
  std::ofstream(path) << "not a zip archive";
  try {
    NpzReader npz(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("text.npz"), std::string::npos);
  }
}

TEST(Npz, TruncatedFileIsAnError) {
  auto path = temp_dir() / "full.npz";
  write_npz(path, sample_members(), NpzCompression::Stored);
  std::string bytes = read_file(path);
  for (size_t keep : {bytes.size() / 2, bytes.size() - 10}) {
    auto cut = temp_dir() / "cut.npz";
    write_file_atomic(cut, std::as_bytes(std::span(bytes.data(), keep)));
    EXPECT_THROW(
        {
          NpzReader npz(cut);
          for (const auto& key : npz.keys()) npz.read(key);
        },
        std::runtime_error)
        << keep;
  }
}

TEST(Npz, WriterLeavesNoTemporaryFiles) {
  auto dir = temp_dir() / "clean";
  std::filesystem::create_directories(dir);
  write_npz(dir / "x.npz", sample_members());
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace vkg::io
