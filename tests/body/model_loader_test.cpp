// Loading the official .npz layout: the procedural model round trip, dtypes, orders and
// compression, and an error naming file and key for every missing key, wrong shape,
// non-finite value and truncated file.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "body/model.h"
#include "io/atomic_file.h"
#include "io/error.h"
#include "tests/body/procedural_fixture.h"

namespace vkg::body {
namespace {

using testing_support::procedural_arrays;
using testing_support::procedural_model;
using testing_support::scratch_dir;

const io::Array& member(const NpzMembers& members, const std::string& key) {
  for (const auto& [name, array] : members)
    if (name == key) return array;
  throw std::logic_error("no member " + key);
}

io::Array& member(NpzMembers& members, const std::string& key) {
  for (auto& [name, array] : members)
    if (name == key) return array;
  throw std::logic_error("no member " + key);
}

// The procedural arrays with a tiny (wrong) posedirs: the loader reads posedirs last, so
// every other check runs on small files.
NpzMembers small_arrays() {
  static const NpzMembers small = [] {
    NpzMembers members = procedural_arrays();
    std::vector<float> one = {0.0f};
    member(members, "posedirs") = io::make_array(std::span<const float>(one), {1});
    return members;
  }();
  return small;
}

std::string load_error(const NpzMembers& members, const std::string& name,
                       const ModelOptions& options = {}) {
  auto path = scratch_dir() / (name + ".npz");
  io::write_npz(path, members, io::NpzCompression::Stored);
  try {
    load_model(path, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(loaded)";
}

void expect_same_model(const Model& a, const Model& b) {
  EXPECT_EQ(a.num_vertices, b.num_vertices);
  EXPECT_EQ(a.v_template, b.v_template);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.shapedirs, b.shapedirs);
  EXPECT_EQ(a.posedirs, b.posedirs);
  EXPECT_EQ(a.j_regressor, b.j_regressor);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.parents, b.parents);
  EXPECT_EQ(a.hand_components, b.hand_components);
  EXPECT_EQ(a.hand_mean, b.hand_mean);
  EXPECT_EQ(a.landmark_faces, b.landmark_faces);
  EXPECT_EQ(a.landmark_bary, b.landmark_bary);
  EXPECT_EQ(a.contour_faces, b.contour_faces);
  EXPECT_EQ(a.contour_bary, b.contour_bary);
}

TEST(ModelLoader, ProceduralRoundTripKeepsEveryValue) {
  const Model& m = procedural_model();
  EXPECT_EQ(m.num_vertices, 10475);
  EXPECT_EQ(m.num_betas, 10);
  EXPECT_EQ(m.num_expression, 10);
  EXPECT_EQ(m.parents[0], -1);
  std::vector<double> v = io::to_double(member(procedural_arrays(), "v_template"), "v");
  EXPECT_EQ(m.v_template, v);
  std::vector<float> posedirs = io::to_float(member(procedural_arrays(), "posedirs"), "p");
  EXPECT_EQ(m.posedirs, posedirs);
}

// float64 and Fortran order on every array but posedirs (which takes the same path and
// would make the file 120 MB), the root parent stored as int64 -1, and stored members
// (the shared fixture is deflated).
TEST(ModelLoader, Float64FortranOrderSignedParentsStored) {
  NpzMembers members = procedural_arrays();
  for (auto& [key, array] : members) {
    if (key == "posedirs" || array.dtype != "<f4") continue;
    std::vector<double> values = io::to_double(array, key);
    io::Array converted = io::make_array(std::span<const double>(values), array.shape);
    if (array.shape.size() >= 2) {
      // Re-store column-major: element (i0, i1, ...) at i0 + n0 * (i1 + n1 * ...).
      std::vector<double> fortran(values.size());
      for (size_t c = 0; c < values.size(); ++c) {
        size_t rest = c, stored = 0, stride = 1;
        std::vector<size_t> coord(array.shape.size());
        for (size_t d = array.shape.size(); d-- > 0;)
          coord[d] = rest % array.shape[d], rest /= array.shape[d];
        for (size_t d = 0; d < array.shape.size(); ++d)
          stored += coord[d] * stride, stride *= array.shape[d];
        fortran[stored] = values[c];
      }
      converted = io::make_array(std::span<const double>(fortran), array.shape);
      converted.fortran_order = true;
    }
    array = std::move(converted);
  }
  std::vector<int64_t> kintree = io::to_int(member(members, "kintree_table"), "k");
  kintree[0] = -1;
  member(members, "kintree_table") = io::make_array(std::span<const int64_t>(kintree), {2, 55});
  auto path = scratch_dir() / "f8.npz";
  io::write_npz(path, members, io::NpzCompression::Stored);
  // float32 values widen to the same doubles, whatever the stored dtype and order.
  expect_same_model(load_model(path), procedural_model());
}

TEST(ModelLoader, FourHundredColumnShapedirsTakeExpressionsFromColumn300) {
  NpzMembers members = procedural_arrays();
  const io::Array& twenty = member(members, "shapedirs");
  std::vector<float> values = io::to_float(twenty, "s");
  std::vector<float> wide(size_t(10475) * 3 * 400, 0.0f);
  for (size_t r = 0; r < size_t(10475) * 3; ++r)
    for (int l = 0; l < 10; ++l) {
      wide[r * 400 + l] = values[r * 20 + l];
      wide[r * 400 + 300 + l] = values[r * 20 + 10 + l];
    }
  member(members, "shapedirs") = io::make_array(std::span<const float>(wide), {10475, 3, 400});
  auto path = scratch_dir() / "wide.npz";
  io::write_npz(path, members, io::NpzCompression::Deflated);
  EXPECT_EQ(load_model(path).shapedirs, procedural_model().shapedirs);
}

TEST(ModelLoader, EveryMissingKeyIsNamed) {
  for (const char* key : {"v_template", "f", "shapedirs", "posedirs", "J_regressor", "weights",
                          "kintree_table", "hands_componentsl", "hands_componentsr", "hands_meanl",
                          "hands_meanr", "lmk_faces_idx", "lmk_bary_coords"}) {
    NpzMembers members = small_arrays();
    std::erase_if(members, [&](const auto& m) { return m.first == key; });
    std::string error = load_error(members, std::string("missing_") + key);
    EXPECT_NE(error.find(std::string("missing_") + key + ".npz: missing key '" + key + "'"),
              std::string::npos)
        << error;
  }
}

TEST(ModelLoader, EveryWrongShapeIsNamed) {
  const std::vector<std::pair<std::string, std::vector<size_t>>> wrong = {
      {"v_template", {10475, 2}},      {"f", {20858, 4}},           {"shapedirs", {10475, 2, 20}},
      {"J_regressor", {54, 10475}},    {"weights", {10475, 54}},    {"kintree_table", {3, 55}},
      {"hands_componentsl", {45, 44}}, {"hands_componentsr", {45}}, {"hands_meanl", {44}},
      {"hands_meanr", {45, 1}},        {"lmk_faces_idx", {50}},     {"lmk_bary_coords", {51, 2}},
      {"posedirs", {3, 486}}};
  for (const auto& [key, shape] : wrong) {
    NpzMembers members = small_arrays();
    size_t n = 1;
    for (size_t d : shape) n *= d;
    std::vector<float> zeros(n, 0.0f);
    member(members, key) = io::make_array(std::span<const float>(zeros), shape);
    std::string error = load_error(members, "shape_" + key);
    EXPECT_NE(error.find("shape_" + key + ".npz: " + key + ": expected shape"), std::string::npos)
        << key << ": " << error;
  }
}

TEST(ModelLoader, NonFiniteValuesAndBadIndicesAreNamed) {
  NpzMembers members = small_arrays();
  std::vector<float> v = io::to_float(member(members, "v_template"), "v");
  v[77] = std::numeric_limits<float>::quiet_NaN();
  member(members, "v_template") = io::make_array(std::span<const float>(v), {10475, 3});
  EXPECT_NE(load_error(members, "nan").find("nan.npz: v_template: non-finite value"),
            std::string::npos);

  members = small_arrays();
  std::vector<int64_t> f = io::to_int(member(members, "f"), "f");
  f[5] = 10475;
  member(members, "f") = io::make_array(std::span<const int64_t>(f), {f.size() / 3, 3});
  EXPECT_NE(load_error(members, "badface").find("badface.npz: f: element 5"), std::string::npos);

  members = small_arrays();
  std::vector<int64_t> k = io::to_int(member(members, "kintree_table"), "k");
  k[7] = 9;
  member(members, "kintree_table") = io::make_array(std::span<const int64_t>(k), {2, 55});
  EXPECT_NE(load_error(members, "badtree").find("badtree.npz: kintree_table: joint 7"),
            std::string::npos);

  // Once accepted: a vertex that no joint moves, and integer vertex positions.
  members = small_arrays();
  std::vector<float> w = io::to_float(member(members, "weights"), "w");
  std::fill_n(w.begin() + 55 * 300, 55, 0.0f);
  member(members, "weights") = io::make_array(std::span<const float>(w), {10475, 55});
  EXPECT_NE(load_error(members, "zero_weights")
                .find("zero_weights.npz: weights: vertex 300 has all-zero skinning weights"),
            std::string::npos);
  members = small_arrays();
  std::vector<int32_t> iv(10475 * 3, 0);
  member(members, "v_template") = io::make_array(std::span<const int32_t>(iv), {10475, 3});
  EXPECT_NE(load_error(members, "int_template").find("v_template: expected float32 or float64"),
            std::string::npos);
}

TEST(ModelLoader, TruncatedFileIsAnErrorNamingIt) {
  std::string bytes = io::read_file(testing_support::procedural_model_file());
  for (size_t keep : {bytes.size() / 3, bytes.size() - 100}) {
    auto path = scratch_dir() / "truncated.npz";
    io::write_file_atomic(path, std::as_bytes(std::span(bytes.data(), keep)));
    try {
      load_model(path);
      ADD_FAILURE() << "loaded a file cut at " << keep;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("truncated.npz"), std::string::npos) << e.what();
    }
  }
}

TEST(ModelLoader, MoreCoefficientsThanTheFileHasIsAnError) {
  EXPECT_NE(load_error(small_arrays(), "eleven", {11, 10}).find("asked for 11 shape"),
            std::string::npos);
  Model m = load_model(testing_support::procedural_model_file(), {4, 2});
  EXPECT_EQ(m.num_shape_coefficients(), 6);
  const Model& full = procedural_model();
  EXPECT_EQ(m.shapedirs[6 * 5 + 4], full.shapedirs[20 * 5 + 10]);  // first expression column
}

// Arrays in memory take the file's checks and give the file's model; their messages name the
// source they were given.
TEST(ModelLoader, ArraysInMemoryLoadAsTheirFileDoes) {
  expect_same_model(load_model(procedural_arrays(), "in memory"), procedural_model());
  NpzMembers members = small_arrays();
  std::erase_if(members, [](const auto& m) { return m.first == "weights"; });
  EXPECT_THROW(
      {
        try {
          load_model(members, "in memory");
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "in memory: missing key 'weights'");
          throw;
        }
      },
      InputError);
  members = small_arrays();
  std::vector<float> zeros(10475 * 2, 0.0f);
  member(members, "v_template") = io::make_array(std::span<const float>(zeros), {10475, 2});
  try {
    load_model(members, "in memory");
    ADD_FAILURE() << "a two-column v_template loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in memory: v_template: expected shape"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vkg::body
