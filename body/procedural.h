#pragma once
// The procedural body model: the SMPL-X .npz layout (10475 vertices, 55 joints with the
// SMPL-X parents; the arrays are listed below) filled with a humanoid built from capsules and
// ellipsoids, so that everything runs and is tested without the non-redistributable
// SMPL-X weights. make-model writes it as an ordinary .npz; load_procedural_model gives its
// arrays to load_model as they are, through the same checks a user's file passes.
//
// Contents: v_template (10475 x 3) from procedural_shape.h, f (20858 x 3: 23 closed parts),
// shapedirs 10475 x 3 x 20 (10 smooth body-shape fields, then 10 face-local expression
// fields), posedirs (small smooth bulges around each joint), J_regressor (local vertex
// weights that reproduce the rest joints exactly), weights (at most 4 joints per vertex,
// blended smoothly across each joint), kintree_table, orthonormal hand PCA bases with a
// slightly curled mean hand, 51 face landmarks on the head's front (int64 face indices, as
// smplx needs) and the 79 x 17 face-contour table (dynamic_lmk_*) for smplx's
// use_face_contour. The 21 SMPL-X
// vertex joints (joint_map.h) sit at the nose, eyes, ears, toes, heels and fingertips.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "body/model.h"
#include "io/npz.h"

namespace vkg::body {

// `seed` varies the random parts (smooth shape fields, corrective directions, hand PCA
// bases); the geometry is the same for every seed.
NpzMembers procedural_model_arrays(uint32_t seed = 0);
void write_procedural_model(const std::filesystem::path& path, uint32_t seed = 0,
                            io::NpzCompression compression = io::NpzCompression::Deflated);

// The procedural model loaded from its arrays in memory (no file is written).
Model load_procedural_model(uint32_t seed = 0);

// The rest joints (55 x 3) that J_regressor reproduces from v_template.
std::vector<double> procedural_rest_joints();

}  // namespace vkg::body
