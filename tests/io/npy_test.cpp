#include "io/npy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "io/atomic_file.h"

namespace vkg::io {
namespace {

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("vkg_io_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Npy, RoundTripFloat32) {
  std::vector<float> values = {1, 2, 3, 4, 5, 6};
  auto path = temp_dir() / "a.npy";
  write_npy(path, make_array(std::span<const float>(values), {2, 3}));
  Array a = read_npy(path);
  EXPECT_EQ(a.dtype, "<f4");
  EXPECT_EQ(a.shape, (std::vector<size_t>{2, 3}));
  EXPECT_EQ(to_float(a, "a"), values);
}

TEST(Npy, HeaderIsAlignedTo64Bytes) {
  std::vector<double> values = {1.5};
  std::string bytes = serialize_npy(make_array(std::span<const double>(values), {1}));
  EXPECT_EQ((bytes.size() - sizeof(double)) % 64, 0u);
}

TEST(Npy, ScalarAndEmptyShapes) {
  std::vector<double> one = {30.0};
  Array scalar = parse_npy(serialize_npy(make_array(std::span<const double>(one), {})), "s");
  EXPECT_TRUE(scalar.shape.empty());
  EXPECT_EQ(to_double(scalar, "s"), one);
  std::vector<float> none;
  Array empty = parse_npy(serialize_npy(make_array(std::span<const float>(none), {0, 29})), "e");
  EXPECT_EQ(empty.shape, (std::vector<size_t>{0, 29}));
  EXPECT_EQ(empty.size(), 0u);
}

TEST(Npy, FortranOrderIsConvertedToCOrder) {
  // C-order [[0,1,2],[3,4,5]] stored column-major is 0 3 1 4 2 5.
  std::vector<double> stored = {0, 3, 1, 4, 2, 5};
  Array a = make_array(std::span<const double>(stored), {2, 3});
  a.fortran_order = true;
  Array back = parse_npy(serialize_npy(a), "f");
  EXPECT_TRUE(back.fortran_order);
  EXPECT_EQ(to_double(back, "f"), (std::vector<double>{0, 1, 2, 3, 4, 5}));
}

TEST(Npy, IntegersConvert) {
  std::vector<uint32_t> values = {4294967295u, 0, 7};
  Array a = parse_npy(serialize_npy(make_array(std::span<const uint32_t>(values), {3})), "i");
  EXPECT_EQ(to_int(a, "i"), (std::vector<int64_t>{4294967295LL, 0, 7}));
  std::vector<float> f = {1.0f};
  EXPECT_THROW(to_int(make_array(std::span<const float>(f), {1}), "f"), std::runtime_error);
}

// Every numeric dtype a file may store reads as the same numbers through each conversion.
template <typename T>
Array stored_as(const char* dtype, std::vector<T> values) {
  Array a;
  a.dtype = dtype;
  a.shape = {values.size()};
  a.data.assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  return a;
}

TEST(Npy, EveryNumericDtypeConverts) {
  const std::vector<double> small = {0, 1, 100};
  for (const Array& a :
       {stored_as<int8_t>("|i1", {0, 1, 100}), stored_as<int16_t>("<i2", {0, 1, 100}),
        stored_as<int32_t>("<i4", {0, 1, 100}), stored_as<int64_t>("<i8", {0, 1, 100}),
        stored_as<uint8_t>("|u1", {0, 1, 100}), stored_as<uint16_t>("<u2", {0, 1, 100}),
        stored_as<uint32_t>("<u4", {0, 1, 100}), stored_as<uint64_t>("<u8", {0, 1, 100}),
        stored_as<float>("<f4", {0, 1, 100}), stored_as<double>("<f8", {0, 1, 100})}) {
    EXPECT_EQ(to_double(a, a.dtype), small) << a.dtype;
    EXPECT_EQ(to_float(a, a.dtype), (std::vector<float>{0, 1, 100})) << a.dtype;
    if (a.dtype[1] != 'f') {
      EXPECT_EQ(to_int(a, a.dtype), (std::vector<int64_t>{0, 1, 100})) << a.dtype;
    }
  }
  EXPECT_EQ(to_double(stored_as<int8_t>("|i1", {-128, -1}), "i1"), (std::vector<double>{-128, -1}));
  EXPECT_EQ(to_int(stored_as<int16_t>("<i2", {-32768}), "i2"), (std::vector<int64_t>{-32768}));
  // Booleans are 0 or 1 whatever byte holds them; 64-bit integers keep all their bits.
  EXPECT_EQ(to_double(stored_as<uint8_t>("|b1", {0, 1, 2}), "b1"), (std::vector<double>{0, 1, 1}));
  EXPECT_EQ(to_int(stored_as<int64_t>("<i8", {(int64_t(1) << 62) + 1}), "i8"),
            (std::vector<int64_t>{(int64_t(1) << 62) + 1}));
  EXPECT_EQ(to_int(stored_as<uint64_t>("<u8", {4294967295u}), "u8"),
            (std::vector<int64_t>{4294967295LL}));
  // A float64 rounds once to float32.
  EXPECT_EQ(to_float(stored_as<double>("<f8", {0.1}), "f8"), (std::vector<float>{0.1f}));
}

std::string error_of(std::string_view bytes) {
  try {
    parse_npy(bytes, "bad.npy");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Npy, BadInputsNameTheFileAndTheProblem) {
  std::vector<float> values(12, 1.0f);
  std::string good = serialize_npy(make_array(std::span<const float>(values), {3, 4}));
  EXPECT_NE(error_of("").find("bad.npy: not a .npy"), std::string::npos);
  EXPECT_NE(error_of("hello world, not numpy").find("bad magic"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, 20)).find("truncated npy header"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, good.size() - 4)).find("truncated"), std::string::npos);
  EXPECT_NE(error_of(good + "xxxx").find("file holds"), std::string::npos);
  std::string big_endian = good;
  big_endian.replace(big_endian.find("<f4"), 3, ">f4");
  EXPECT_NE(error_of(big_endian).find("unsupported dtype"), std::string::npos);
}

TEST(Npy, RequireShapeAndFinite) {
  std::vector<float> values = {1, 2, std::numeric_limits<float>::quiet_NaN(), 4};
  Array a = make_array(std::span<const float>(values), {2, 2});
  EXPECT_NO_THROW(require_shape(a, {kAny, 2}, "x"));
  try {
    require_shape(a, {2, 29}, "features.npy");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "features.npy: expected shape [2, 29], got [2, 2]");
  }
  auto f = to_float(a, "x");
  EXPECT_THROW(require_finite(std::span<const float>(f), "x"), std::runtime_error);
}

}  // namespace
}  // namespace vkg::io
