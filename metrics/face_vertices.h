#pragma once
// The face vertices behind EMAGE's face MSE and LVD (docs/references.md "The field's metrics as
// BEAT/EMAGE compute them"): SMPL-X posed by its expression and jaw alone (global orientation,
// body, eyes, hands and translation at zero), with the reference's body shape for both the
// reference and the generated motion, so that only the face is compared.
//
// With every joint but the jaw at zero rotation only the jaw and the joints below it move,
// all by the jaw's transform, so body/lbs.h's full skinning reduces to, per vertex,
//   p = v_template + shapedirs [betas | expression] + posedirs_jaw (R_jaw - I)
//   v = (W - w) p + w (R_jaw (p - J_jaw) + J_jaw)
// with w the vertex's weight on the jaw and the joints below it, W its total weight (1 up to
// the model file's rounding) and J_jaw regressed from the shaped vertices as lbs.h does. Only
// the vertices that an expression direction or the jaw's skinning moves are posed: no other
// joint's correctives, no full chain, no vertex list.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "body/model.h"
#include "body/motion.h"

namespace vkg::metrics {

class FaceModel {
 public:
  // `betas` beyond the model's count are dropped, missing ones are zero (as Motion::frame).
  FaceModel(const body::Model& model, std::span<const double> betas);

  // The face: ascending model vertex indices with a nonzero expression direction component or
  // a nonzero weight on the jaw (or a joint below it).
  const std::vector<int>& vertices() const { return vertices_; }
  int count() const { return int(vertices_.size()); }

  // The face vertices of frames [first, first + frames) of `motion`, [frames, count(), 3],
  // metres: its expressions (beyond the model's count dropped) and jaw; the rest of its pose,
  // its translation and its betas are ignored.
  std::vector<double> positions(const body::Motion& motion, int first, int frames) const;

 private:
  int expressions_ = 0;
  std::vector<int> vertices_;
  Eigen::VectorXd rest_;        // 3 count: v_template + shapedirs betas
  Eigen::MatrixXd directions_;  // 3 count x (expressions_ + 9): expression, then jaw posedirs
  Eigen::VectorXd jaw_weight_;  // count: w
  Eigen::VectorXd weight_sum_;  // count: W
  Eigen::Vector3d jaw_rest_;    // J_jaw of the shape without expression
  Eigen::Matrix3Xd jaw_shift_;  // 3 x expressions_: J_jaw per unit of each expression
};

// Sums over frames and face vertices, so that clips can be pooled as EMAGE pools them
// (weighted by frames); the means are NaN when nothing was added.
struct FaceErrorSums {
  double squared = 0;           // |v_gen - v_ref|^2, m^2
  long long vertex_frames = 0;  // frames x face vertices
  // |(v_gen,t - v_gen,t-1) - (v_ref,t - v_ref,t-1)|_1 (|dx| + |dy| + |dz|) over frames 1.., in
  // metres per frame (frame differences, not multiplied by the frame rate).
  double velocity = 0;
  long long vertex_steps = 0;  // (frames - 1) x face vertices

  void add(const FaceErrorSums& other);
  double mse() const { return squared / double(vertex_frames); }  // m^2
  double lvd() const { return velocity / double(vertex_steps); }  // m per frame
};

// `reference` and `generated` must have the same number of frames; `face` should carry the
// reference's betas.
FaceErrorSums face_error_sums(const FaceModel& face, const body::Motion& reference,
                              const body::Motion& generated);

}  // namespace vkg::metrics
