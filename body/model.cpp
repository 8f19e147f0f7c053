#include "body/model.h"

#include <stdexcept>
#include <type_traits>
#include <utility>

#include "body/joint_map.h"
#include "io/error.h"
#include "io/npz.h"

namespace vkg::body {
namespace {

using io::kAny;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

// Columns 0..offset-1 are body shape, the rest expression.
size_t expression_offset_for(size_t columns, const std::string& where) {
  if (columns == 400) return 300;
  if (columns == 20) return 10;
  fail(where, "expected 400 (300 shape + 100 expression) or 20 (10 + 10) columns, got " +
                  std::to_string(columns));
}

// The arrays of a model already in memory, read the way an archive's members are: messages
// name `name` where they would name the file.
class MemoryArrays {
 public:
  MemoryArrays(const NpzMembers& members, std::string name)
      : members_(members), name_(std::move(name)) {}
  const std::string& name() const { return name_; }
  bool contains(const std::string& key) const { return find(key) != nullptr; }
  const io::Array& read(const std::string& key) const {
    if (const io::Array* array = find(key)) return *array;
    fail(name_, "missing key '" + key + "'");
  }
  std::string where(const std::string& key) const { return name_ + ": " + key; }

 private:
  const io::Array* find(const std::string& key) const {
    for (const auto& [name, array] : members_)
      if (name == key) return &array;
    return nullptr;
  }
  const NpzMembers& members_;
  std::string name_;
};

std::string name_of(const io::NpzReader& npz) {
  return npz.path().string();
}
std::string name_of(const MemoryArrays& arrays) {
  return arrays.name();
}

// Source: io::NpzReader or MemoryArrays. An archive's read() returns a fresh array and the
// memory's a reference; `const auto&` binds either.
template <class Value = double, class Source>
std::vector<Value> read_floats(const Source& npz, const std::string& key,
                               const std::vector<size_t>& shape) {
  const auto& array = npz.read(key);
  io::require_shape(array, shape, npz.where(key));
  if (array.dtype[1] != 'f')
    fail(npz.where(key), "expected float32 or float64, got dtype '" + array.dtype + "'");
  std::vector<Value> values;
  if constexpr (std::is_same_v<Value, float>)
    values = io::to_float(array, npz.where(key));
  else
    values = io::to_double(array, npz.where(key));
  io::require_finite(values, npz.where(key));
  return values;
}

template <class Source>
std::vector<int64_t> read_ints(const Source& npz, const std::string& key,
                               const std::vector<size_t>& shape) {
  if (!npz.contains(key)) fail(name_of(npz), "missing key '" + key + "'");
  const auto& array = npz.read(key);
  io::require_shape(array, shape, npz.where(key));
  return io::to_int(array, npz.where(key));
}

template <class Source>
std::vector<uint32_t> checked_indices(const Source& npz, const std::string& key,
                                      const std::vector<int64_t>& values, int64_t limit,
                                      const std::string& what) {
  std::vector<uint32_t> out(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i] < 0 || values[i] >= limit)
      fail(npz.where(key), "element " + std::to_string(i) + " = " + std::to_string(values[i]) +
                               " is not a valid " + what + " index (0.." +
                               std::to_string(limit - 1) + ")");
    out[i] = static_cast<uint32_t>(values[i]);
  }
  return out;
}

// The official files store the root's parent as -1 (int) or 4294967295 (uint32).
template <class Source>
std::array<int, kJoints> read_parents(const Source& npz) {
  std::vector<int64_t> table = read_ints(npz, "kintree_table", {2, kJoints});
  std::array<int, kJoints> parents{};
  if (table[0] != -1 && table[0] != 4294967295LL)
    fail(npz.where("kintree_table"),
         "root parent is " + std::to_string(table[0]) + ", expected -1 or 4294967295");
  parents[0] = -1;
  for (int i = 1; i < kJoints; ++i) {
    if (table[i] < 0 || table[i] >= i)
      fail(npz.where("kintree_table"), "joint " + std::to_string(i) + " has parent " +
                                           std::to_string(table[i]) +
                                           "; parents must precede their children");
    parents[i] = static_cast<int>(table[i]);
  }
  return parents;
}

template <class Source>
void read_shapedirs(const Source& npz, const ModelOptions& options, Model& model) {
  const std::string where = npz.where("shapedirs");
  const auto& array = npz.read("shapedirs");
  io::require_shape(array, {size_t(model.num_vertices), 3, kAny}, where);
  size_t columns = array.shape[2];
  size_t expression_offset = expression_offset_for(columns, where);
  size_t body_columns = expression_offset, expression_columns = columns - expression_offset;
  if (options.num_betas < 0 || size_t(options.num_betas) > body_columns)
    fail(where, "asked for " + std::to_string(options.num_betas) +
                    " shape coefficients, file has " + std::to_string(body_columns));
  if (options.num_expression < 0 || size_t(options.num_expression) > expression_columns)
    fail(where, "asked for " + std::to_string(options.num_expression) +
                    " expression coefficients, file has " + std::to_string(expression_columns));
  if (array.dtype[1] != 'f')
    fail(where, "expected float32 or float64, got dtype '" + array.dtype + "'");
  std::vector<double> all = io::to_double(array, where);
  io::require_finite(all, where);
  model.num_betas = options.num_betas;
  model.num_expression = options.num_expression;
  size_t used = size_t(model.num_betas) + size_t(model.num_expression);
  size_t rows = size_t(model.num_vertices) * 3;
  model.shapedirs.resize(rows * used);
  for (size_t r = 0; r < rows; ++r) {
    const double* src = all.data() + r * columns;
    double* dst = model.shapedirs.data() + r * used;
    for (int l = 0; l < model.num_betas; ++l) dst[l] = src[l];
    for (int l = 0; l < model.num_expression; ++l)
      dst[model.num_betas + l] = src[expression_offset + l];
  }
}

template <class Source>
Model load_from(const Source& npz, const ModelOptions& options) {
  for (const char* key : {"v_template", "f", "shapedirs", "posedirs", "J_regressor", "weights",
                          "kintree_table", "hands_componentsl", "hands_componentsr", "hands_meanl",
                          "hands_meanr", "lmk_faces_idx", "lmk_bary_coords"})
    if (!npz.contains(key)) fail(name_of(npz), "missing key '" + std::string(key) + "'");
  Model model;
  model.source = name_of(npz);
  model.v_template = read_floats(npz, "v_template", {kAny, 3});
  model.num_vertices = static_cast<int>(model.v_template.size() / 3);
  // The 127-joint set reads fixed SMPL-X vertex ids (joint_map.h).
  if (model.num_vertices <= kHighestVertexJointId)
    fail(npz.where("v_template"), "has " + std::to_string(model.num_vertices) +
                                      " vertices; the SMPL-X vertex joints need at least " +
                                      std::to_string(kHighestVertexJointId + 1));
  const size_t V = size_t(model.num_vertices);

  model.faces = checked_indices(npz, "f", read_ints(npz, "f", {kAny, 3}), int64_t(V), "vertex");
  read_shapedirs(npz, options, model);
  model.j_regressor = read_floats(npz, "J_regressor", {size_t(kJoints), V});
  model.weights = read_floats(npz, "weights", {V, size_t(kJoints)});
  // A vertex bound to no joint (or pulled by negative weights) would not move with the body.
  for (size_t v = 0; v < V; ++v) {
    double sum = 0;
    for (int j = 0; j < kJoints; ++j) {
      double w = model.weights[v * kJoints + j];
      if (w < 0)
        fail(npz.where("weights"), "vertex " + std::to_string(v) + " has a negative weight " +
                                       std::to_string(w) + " for joint " + std::to_string(j));
      sum += w;
    }
    if (sum < 1e-6)
      fail(npz.where("weights"),
           "vertex " + std::to_string(v) +
               " has all-zero skinning weights; expected weights summing to 1");
  }
  model.parents = read_parents(npz);
  const char* side_suffix[2] = {"l", "r"};
  for (int s = 0; s < 2; ++s) {
    model.hand_components[s] = read_floats(npz, std::string("hands_components") + side_suffix[s],
                                           {size_t(kHandPose), size_t(kHandPose)});
    model.hand_mean[s] =
        read_floats(npz, std::string("hands_mean") + side_suffix[s], {size_t(kHandPose)});
  }
  model.landmark_faces = checked_indices(npz, "lmk_faces_idx",
                                         read_ints(npz, "lmk_faces_idx", {size_t(kFaceLandmarks)}),
                                         int64_t(model.num_faces()), "face");
  model.landmark_bary = read_floats(npz, "lmk_bary_coords", {model.landmark_faces.size(), 3});
  if (npz.contains("dynamic_lmk_faces_idx") || npz.contains("dynamic_lmk_bary_coords")) {
    model.contour_faces = checked_indices(npz, "dynamic_lmk_faces_idx",
                                          read_ints(npz, "dynamic_lmk_faces_idx", {79, 17}),
                                          int64_t(model.num_faces()), "face");
    model.contour_bary = read_floats(npz, "dynamic_lmk_bary_coords", {79, 17, 3});
  }
  // The largest array last: every cheaper check has passed by then.
  model.posedirs = read_floats<float>(npz, "posedirs", {V, 3, size_t(kPoseFeatures)});
  return model;
}

}  // namespace

ShapeColumns shape_columns(const std::filesystem::path& path) {
  io::NpzReader npz(path);
  io::NpyHeader header = npz.header("shapedirs");
  const std::string where = npz.where("shapedirs");
  if (header.shape.size() != 3)
    fail(where, "expected shape [V, 3, columns], got " + io::shape_string(header.shape));
  size_t offset = expression_offset_for(header.shape[2], where);
  return {int(offset), int(header.shape[2] - offset)};
}

Model load_model(const std::filesystem::path& path, const ModelOptions& options) {
  return load_from(io::NpzReader(path), options);
}

Model load_model(const NpzMembers& arrays, const std::string& name, const ModelOptions& options) {
  return load_from(MemoryArrays(arrays, name), options);
}

}  // namespace vkg::body
