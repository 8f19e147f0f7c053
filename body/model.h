#pragma once
// The SMPL-X body model as the official .npz distributes it, loaded with full validation.
// Only the blend-shape columns that will be used are kept (num_betas body-shape columns and
// num_expression expression columns), in double precision so that the CPU reference LBS
// accumulates in double whatever the file's dtype.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/npy.h"

namespace vkg::body {

inline constexpr int kJoints = 55;
inline constexpr int kPoseFeatures = 9 * (kJoints - 1);  // (R - I) of joints 1..54
inline constexpr int kHandPose = 45;                     // 15 joints x 3 axis-angle values

enum class Side { Left = 0, Right = 1 };

// An .npz archive's members in memory: each key (without ".npy") with its array.
using NpzMembers = std::vector<std::pair<std::string, io::Array>>;

struct ModelOptions {
  int num_betas = 10;
  int num_expression = 10;
};

struct Model {
  std::string source;  // the file it came from, for messages
  int num_vertices = 0;
  int num_betas = 0;
  int num_expression = 0;
  std::vector<double> v_template;  // V x 3
  std::vector<uint32_t> faces;     // F x 3, counter-clockwise seen from outside
  std::vector<double> shapedirs;   // (V*3) x (num_betas + num_expression), betas first
  // (V*3) x 486, in float32 whatever the file stores, as smplx and the GPU kernels keep it:
  // 15 M values, the largest array by far.
  std::vector<float> posedirs;
  std::vector<double> j_regressor;                     // 55 x V
  std::vector<double> weights;                         // V x 55
  std::array<int, kJoints> parents{};                  // parents[0] = -1; parents[i] < i
  std::array<std::vector<double>, 2> hand_components;  // by Side: 45 x 45, row k = component k
  std::array<std::vector<double>, 2> hand_mean;        // by Side: 45
  std::vector<uint32_t> landmark_faces;                // 51 face indices
  std::vector<double> landmark_bary;  // 51 x 3 barycentric weights of the face's corners
  // The face contour per head turn (optional keys dynamic_lmk_*; empty when absent):
  // 79 turns x 17 face indices and 79 x 17 x 3 weights.
  std::vector<uint32_t> contour_faces;
  std::vector<double> contour_bary;

  int num_faces() const { return static_cast<int>(faces.size() / 3); }
  int num_shape_coefficients() const { return num_betas + num_expression; }
  int num_landmarks() const { return static_cast<int>(landmark_faces.size()); }
};

// How many body-shape and expression columns a model file's shapedirs holds (300 + 100 for
// v1.1, 10 + 10 for v1.0), read from its header alone.
struct ShapeColumns {
  int betas = 0;
  int expression = 0;
};
ShapeColumns shape_columns(const std::filesystem::path& path);

// Loads v_template, f, shapedirs, posedirs, J_regressor, weights, kintree_table,
// hands_components{l,r}, hands_mean{l,r}, lmk_faces_idx and lmk_bary_coords, and when
// present dynamic_lmk_faces_idx and dynamic_lmk_bary_coords (float32 or
// float64, C or Fortran order; other keys are ignored). shapedirs may hold 400 columns
// (300 body shape + 100 expression, v1.1) or 20 (10 + 10, v1.0). Every problem is a
// vkg::InputError naming the file and the key.
Model load_model(const std::filesystem::path& path, const ModelOptions& options = {});
// The same loading and checks for a model whose arrays are already in memory (the procedural
// model); messages name `name` where they would name the file.
Model load_model(const NpzMembers& arrays, const std::string& name,
                 const ModelOptions& options = {});

}  // namespace vkg::body
