// Files made to break readers: headers that lie, archives that lie about their sizes or
// inflate without end, repeated member names, and paths that are not regular files. Each
// must end in one InputError naming the file, quickly and without a large allocation.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/atomic_file.h"
#include "io/error.h"
#include "io/input_file.h"
#include "io/npy.h"
#include "io/npz.h"

namespace vkg::io {
namespace {

std::filesystem::path temp_dir() {
  auto dir =
      std::filesystem::temp_directory_path() / ("vkg_hostile_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The message of the InputError that `read` throws, or "(no error)".
template <typename F>
std::string input_error(F read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string npy_with_header(const std::string& dict, const std::string& data) {
  std::string header = dict;
  size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  uint16_t len = static_cast<uint16_t>(header.size());
  out.append(reinterpret_cast<const char*>(&len), 2);
  return out + header + data;
}

std::string parse_error(const std::string& bytes) {
  return input_error([&] { parse_npy(bytes, "x.npy"); });
}

TEST(HostileNpy, ShapeInsideAnotherKeysStringIsNotTheShape) {
  // A reader that searches for "'shape'" finds it inside descr's string.
  std::string bytes = npy_with_header(
      "{'descr': \"<f4', 'shape': (1,), 'x': '\", 'fortran_order': False, 'shape': (2,), }",
      std::string(8, '\0'));
  EXPECT_NE(parse_error(bytes).find("unsupported dtype"), std::string::npos);
}

TEST(HostileNpy, TheHeaderIsParsedAsADict) {
  std::string eight(8, '\0');
  EXPECT_EQ(
      parse_npy(npy_with_header("{'shape': (2,), 'descr': '<f4', 'fortran_order': False}", eight),
                "x")
          .shape,
      (std::vector<size_t>{2}));
  EXPECT_NE(parse_error(npy_with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), "
                                        "'shape': (1,), }",
                                        eight))
                .find("repeats 'shape'"),
            std::string::npos);
  EXPECT_NE(
      parse_error(npy_with_header("{'descr': '<f4', 'fortran_order': False}", eight)).find("lacks"),
      std::string::npos);
  EXPECT_NE(
      parse_error(npy_with_header("{'descr': '<f4', 'fortran_order': Maybe, 'shape': (2,)}", eight))
          .find("fortran_order"),
      std::string::npos);
  EXPECT_NE(
      parse_error(npy_with_header(
                      "{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (2,)}", eight))
          .find("structured arrays"),
      std::string::npos);
  EXPECT_NE(
      parse_error(
          npy_with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), 'x': 1}", eight))
          .find("unexpected npy header key 'x'"),
      std::string::npos);
  EXPECT_NE(parse_error(
                npy_with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (2,)}x", eight))
                .find("text after"),
            std::string::npos);
}

TEST(HostileNpy, ElementCountsThatOverflowAreRefused) {
  // 32768 x 2^49 float64 elements is 2^67 bytes: a 64-bit product wraps to 0.
  std::string bytes = npy_with_header(
      "{'descr': '<f8', 'fortran_order': False, 'shape': (32768, 562949953421312), }", "");
  EXPECT_NE(parse_error(bytes).find("overflows"), std::string::npos);
  std::string digits = npy_with_header(
      "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999999,), }", "");
  EXPECT_NE(parse_error(digits).find("overflows"), std::string::npos);
}

TEST(HostileNpy, FileSizeIsCheckedBeforeTheDataIsRead) {
  auto path = temp_dir() / "claims_a_terabyte.npy";
  write_bytes(path, npy_with_header(
                        "{'descr': '<f4', 'fortran_order': False, 'shape': (1000000, 250000), }",
                        std::string(64, '\0')));
  EXPECT_NE(input_error([&] { read_npy(path); }).find("claims_a_terabyte.npy: array [1000000"),
            std::string::npos);
}

TEST(HostileFiles, OnlyRegularFilesAreRead) {
  auto dir = temp_dir() / "a_folder.npy";
  std::filesystem::create_directories(dir);
  EXPECT_NE(input_error([&] { read_npy(dir); }).find("a_folder.npy: is a directory"),
            std::string::npos);
  EXPECT_NE(input_error([&] { NpzReader npz(dir); }).find("a_folder.npy: is a directory"),
            std::string::npos);

  auto fifo = temp_dir() / "fifo.npy";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto start = std::chrono::steady_clock::now();
  EXPECT_NE(input_error([&] { read_npy(fifo); }).find("fifo.npy: is not a regular file"),
            std::string::npos);
  EXPECT_NE(input_error([&] { NpzReader npz(fifo); }).find("is not a regular file"),
            std::string::npos);

  auto zero = temp_dir() / "zero.npz";
  std::filesystem::remove(zero);
  std::filesystem::create_symlink("/dev/zero", zero);
  EXPECT_NE(input_error([&] { NpzReader npz(zero); }).find("zero.npz: is not a regular file"),
            std::string::npos);
  EXPECT_NE(input_error([&] { read_file(zero); }).find("is not a regular file"), std::string::npos);
  // Neither blocked on the FIFO nor read gigabytes from /dev/zero.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_NE(input_error([&] { require_regular_file(temp_dir() / "absent"); }).find("no such file"),
            std::string::npos);
}

// An archive written by libzip, then edited byte by byte.
std::string archive_bytes(const std::vector<std::pair<std::string, Array>>& members,
                          NpzCompression compression) {
  auto path = temp_dir() / "source.npz";
  write_npz(path, members, compression);
  return read_file(path);
}

void put32(std::string& bytes, size_t at, uint32_t value) {
  std::memcpy(bytes.data() + at, &value, 4);
}

// Sets the uncompressed size of every member, in its local header and central directory.
std::string with_claimed_size(std::string bytes, uint32_t size) {
  for (size_t at = 0; (at = bytes.find("PK\x03\x04", at)) != std::string::npos; at += 4)
    put32(bytes, at + 22, size);
  for (size_t at = 0; (at = bytes.find("PK\x01\x02", at)) != std::string::npos; at += 4)
    put32(bytes, at + 24, size);
  return bytes;
}

std::vector<std::pair<std::string, Array>> one_member(size_t n) {
  std::vector<float> v(n, 0.0f);
  return {{"poses", make_array(std::span<const float>(v), {n})}};
}

TEST(HostileNpz, SizeClaimsAreCheckedBeforeAllocating) {
  for (auto compression : {NpzCompression::Stored, NpzCompression::Deflated}) {
    auto path = temp_dir() / "lying.npz";
    // ~4 GB claimed by a file of a few hundred bytes: impossible for either method.
    write_bytes(path, with_claimed_size(archive_bytes(one_member(4), compression), 0xFFFFFF00u));
    auto start = std::chrono::steady_clock::now();
    std::string message = input_error([&] { NpzReader(path).read("poses"); });
    EXPECT_NE(message.find("lying.npz: poses: "), std::string::npos) << message;
    EXPECT_NE(message.find("claims"), std::string::npos) << message;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  }
}

TEST(HostileNpz, MembersMustHoldExactlyWhatTheirHeaderNeeds) {
  // A plausible claim (within deflate's ratio) that disagrees with the npy header.
  auto path = temp_dir() / "bigger_claim.npz";
  std::string bytes = archive_bytes(one_member(10000), NpzCompression::Deflated);
  write_bytes(path, with_claimed_size(bytes, 40128 + 4000));
  EXPECT_NE(input_error([&] {
              NpzReader(path).read("poses");
            }).find("needs 40000 bytes, the archive claims 44000"),
            std::string::npos);
}

TEST(HostileNpz, InflationStopsAtTheCap) {
  // An honest member of 8 MB of zeros (a few kB deflated) against a 1 MB cap.
  auto path = temp_dir() / "bomb.npz";
  write_npz(path, one_member(size_t(2) << 20), NpzCompression::Deflated);
  EXPECT_LT(std::filesystem::file_size(path), 100000u);
  EXPECT_NE(input_error([&] {
              NpzReader(path, size_t(1) << 20).read("poses");
            }).find("more than the 1048576 this reader takes"),
            std::string::npos);
  EXPECT_EQ(NpzReader(path).read("poses").size(), size_t(2) << 20);
}

TEST(HostileNpz, RepeatedMemberNamesAreAClearError) {
  std::vector<float> v = {1, 2};
  auto members =
      std::vector<std::pair<std::string, Array>>{{"a", make_array(std::span<const float>(v), {2})},
                                                 {"b", make_array(std::span<const float>(v), {2})}};
  std::string bytes = archive_bytes(members, NpzCompression::Stored);
  for (size_t at = 0; (at = bytes.find("b.npy", at)) != std::string::npos;) bytes[at] = 'a';
  auto path = temp_dir() / "twice.npz";
  write_bytes(path, bytes);
  std::string message = input_error([&] { NpzReader npz(path); });
  EXPECT_NE(message.find("twice.npz: "), std::string::npos) << message;
  EXPECT_NE(message.find("same name"), std::string::npos) << message;
}

TEST(HostileNpz, ShapeInTheHeaderBoundsTheRead) {
  // The header is read alone; a member whose header lies about the shape is refused.
  std::vector<float> v(16, 0.0f);
  auto members = std::vector<std::pair<std::string, Array>>{
      {"m", make_array(std::span<const float>(v), {16})}};
  auto path = temp_dir() / "header.npz";
  write_npz(path, members);
  NpyHeader h = NpzReader(path).header("m");
  EXPECT_EQ(h.shape, (std::vector<size_t>{16}));
  EXPECT_EQ(h.data_bytes, 64u);
}

}  // namespace
}  // namespace vkg::io
