#include "io/safetensors.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "io/error.h"

namespace vkg::io {
namespace {

using ::testing::HasSubstr;

// A file from its JSON header and data bytes, with the 8-byte little-endian length in front.
std::string file_of(const std::string& header, const std::string& data) {
  std::string out(8, '\0');
  uint64_t n = header.size();
  for (int i = 0; i < 8; ++i) out[size_t(i)] = char((n >> (8 * i)) & 0xff);
  return out + header + data;
}

std::string floats(std::initializer_list<float> values) {
  std::string bytes(values.size() * 4, '\0');
  std::memcpy(bytes.data(), values.begin(), bytes.size());
  return bytes;
}

std::string parse_error(const std::string& bytes) {
  try {
    parse_safetensors(bytes, "m.safetensors");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Safetensors, ReadsAHandWrittenFile) {
  // Two tensors, listed out of data order, and metadata: as another writer may lay them out.
  std::string header = R"({"b":{"dtype":"F32","shape":[1],"data_offsets":[8,12]},)"
                       R"("__metadata__":{"config":"{\"sigma\": 0.2}"},)"
                       R"("a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})";
  SafeTensors f = parse_safetensors(file_of(header, floats({1.5f, -2.0f, 7.0f})), "m");
  ASSERT_EQ(f.tensors.size(), 2u);
  EXPECT_EQ(f.tensors[0].name, "a");  // data order
  EXPECT_EQ(read_f32(f.at("a", "m"), {2}, "m"), (std::vector<float>{1.5f, -2.0f}));
  EXPECT_EQ(read_f32(f.at("b", "m"), {1}, "m"), (std::vector<float>{7.0f}));
  EXPECT_EQ(f.metadata.at("config"), R"({"sigma": 0.2})");
  EXPECT_EQ(f.find("c"), nullptr);
  EXPECT_THROW(f.at("c", "m"), InputError);
}

TEST(Safetensors, RoundTripKeepsOrderDtypesAndMetadata) {
  std::vector<float> w = {1, 2, 3, 4, 5, 6};
  std::vector<int64_t> n = {12345678901LL};
  SafeTensors f;
  f.tensors.push_back(make_safetensor("layer.weight", std::span<const float>(w), {2, 3}));
  f.tensors.push_back(make_safetensor("bn.num_batches_tracked", std::span<const int64_t>(n), {}));
  f.tensors.push_back(make_safetensor("empty", std::span<const float>(), {0, 3}));
  f.metadata["format"] = "pt";
  std::string bytes = serialize_safetensors(f);
  uint64_t header = 0;
  std::memcpy(&header, bytes.data(), 8);
  EXPECT_EQ((8 + header) % 8, 0u) << "data must start 8-byte aligned";

  SafeTensors g = parse_safetensors(bytes, "rt");
  ASSERT_EQ(g.tensors.size(), 3u);
  EXPECT_EQ(g.tensors[0].name, "layer.weight");
  EXPECT_EQ(g.tensors[1].dtype, "I64");
  EXPECT_TRUE(g.tensors[1].shape.empty());
  EXPECT_EQ(g.tensors[1].size(), 1u);
  int64_t back = 0;
  std::memcpy(&back, g.tensors[1].data.data(), 8);
  EXPECT_EQ(back, 12345678901LL);
  EXPECT_EQ(g.tensors[2].shape, (std::vector<size_t>{0, 3}));
  EXPECT_EQ(g.metadata, f.metadata);
  EXPECT_EQ(serialize_safetensors(g), bytes);
}

TEST(Safetensors, WriteIsAtomicAndReadable) {
  auto dir = std::filesystem::temp_directory_path() / ("vkg_st_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<float> v = {0.25f};
  SafeTensors f;
  f.tensors.push_back(make_safetensor("x", std::span<const float>(v), {1}));
  write_safetensors(dir / "w.safetensors", f);
  EXPECT_EQ(read_safetensors(dir / "w.safetensors").tensors.at(0).data, f.tensors[0].data);
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u) << "no temporary file left behind";
  std::filesystem::remove_all(dir);
}

TEST(Safetensors, RejectsWhatTheReferenceLoaderRejects) {
  const std::string a = R"("a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]})";
  const std::string data = floats({1, 2});
  struct Case {
    const char* what;
    std::string bytes;
    const char* message;
  };
  std::string huge(8, '\0');
  huge[4] = 1;  // 2^32-byte header
  const Case cases[] = {
      {"empty file", "", "shorter than the 8-byte header length"},
      {"header past the end", file_of("{" + a + "}", data).substr(0, 20), "runs past the end"},
      {"header over 100 MB", huge + "{}", "exceeds the 100 MB limit"},
      {"not JSON", file_of("{nope", ""), "not valid JSON"},
      {"JSON array", file_of("[1]", ""), "not a JSON object"},
      {"unknown dtype", file_of(R"({"a":{"dtype":"Q8","shape":[2],"data_offsets":[0,8]}})", data),
       "unknown dtype 'Q8'"},
      {"size mismatch", file_of(R"({"a":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", data),
       "needs 12 bytes, its data_offsets span 8"},
      {"negative shape",
       file_of(R"({"a":{"dtype":"F32","shape":[-2],"data_offsets":[0,8]}})", data),
       "shape entries must be a non-negative integer"},
      {"shape overflow",
       file_of(R"({"a":{"dtype":"F32","shape":[4294967296,4294967296],"data_offsets":[0,8]}})",
               data),
       "more than 2^64"},
      {"reversed offsets",
       file_of(R"({"a":{"dtype":"F32","shape":[0],"data_offsets":[8,0]}})", data),
       "ending before they begin"},
      {"gap", file_of(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})", data),
       "starts at data byte 4, expected 0"},
      {"overlap",
       file_of("{" + a + R"(,"b":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})", data),
       "starts at data byte 4, expected 8"},
      {"trailing bytes", file_of("{" + a + "}", data + "xx"),
       "cover 8 data bytes, the file has 10"},
      {"truncated data", file_of("{" + a + "}", data.substr(0, 6)), "(truncated?)"},
      {"duplicate name", file_of("{" + a + "," + a + "}", data), "'a' is named twice"},
      {"metadata not strings", file_of(R"({"__metadata__":{"n":3}})", ""), "'n' is not a string"},
      {"missing offsets", file_of(R"({"a":{"dtype":"F32","shape":[2]}})", data),
       "needs data_offsets"},
  };
  for (const Case& c : cases) {
    std::string message = parse_error(c.bytes);
    EXPECT_THAT(message, HasSubstr(c.message)) << c.what;
    EXPECT_THAT(message, HasSubstr("m.safetensors")) << c.what;
  }
}

TEST(Safetensors, ReadF32ChecksDtypeShapeAndFiniteness) {
  std::vector<float> v = {1, std::numeric_limits<float>::quiet_NaN()};
  SafeTensor t = make_safetensor("w", std::span<const float>(v), {2});
  auto message = [&](const SafeTensor& tensor, std::vector<size_t> shape) {
    try {
      read_f32(tensor, shape, "m.safetensors");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(t, {2}), HasSubstr("tensor 'w' holds a non-finite value at element 1"));
  EXPECT_THAT(message(t, {1, 2}), HasSubstr("has shape [2], expected [1, 2]"));
  std::vector<int64_t> i = {1, 2};
  EXPECT_THAT(message(make_safetensor("w", std::span<const int64_t>(i), {2}), {2}),
              HasSubstr("has dtype I64, expected F32"));
}

// Found by fuzz_safetensors (UBSan: memcpy to null when reading an empty tensor), replayed
// from tests/corpus/safetensors/empty_and_scalar.safetensors; a sanitizer build fails here.
TEST(Safetensors, ReadF32OfAnEmptyTensorIsEmpty) {
  const std::string header = R"({"empty":{"dtype":"F32","shape":[0,4],"data_offsets":[0,0]},)"
                             R"("one":{"dtype":"F32","shape":[],"data_offsets":[0,4]}})";
  SafeTensors file = parse_safetensors(file_of(header, floats({2.5f})), "m.safetensors");
  EXPECT_TRUE(read_f32(file.at("empty", "m"), {0, 4}, "m").empty());
  EXPECT_EQ(read_f32(file.at("one", "m"), {}, "m"), std::vector<float>{2.5f});
}

// A tensor made by hand (not by the parser) whose bytes do not fill its shape is refused,
// not read past its end.
TEST(Safetensors, ReadF32RefusesBytesThatDoNotFillTheShape) {
  SafeTensor short_tensor{"w", "F32", {3}, std::string(8, '\0')};
  try {
    read_f32(short_tensor, {3}, "m.safetensors");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("m.safetensors: tensor 'w' holds 8 bytes"));
    EXPECT_THAT(e.what(), HasSubstr("needs 12"));
  }
}

}  // namespace
}  // namespace vkg::io
