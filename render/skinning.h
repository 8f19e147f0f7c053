#pragma once
// SMPL-X skinning on the GPU, batched over frames. Per batch, one recording replayed:
//   1. J = [1 | betas | expression] x joint basis             (GEMM, [T, 55*3])
//   2. kinematic chain per frame: rotations, pose feature, transforms, posed joints
//   3. v_posed = [1 | betas | expression | pose feature] x [v_template; shapedirs; posedirs]
//                                                              (one GEMM, [T, V*3])
//   4. linear blend skinning with each vertex's non-zero weights, + translation
//   5. per-vertex normals by gathering over each vertex's faces (deterministic), written
//      with the positions into the interleaved vertex buffer
//   6. the 72 vertex joints and face landmarks of the 127-joint set
// The joint basis is J_regressor applied to the template and to every blend shape, which
// is the same linear map as regressing the shaped mesh (docs/references.md step 2).
//
// Output layout: vertices() is a vertex buffer of float32 [max_batch, V, 6]: frame t,
// vertex v at byte offset (t*V + v) * 24, position xyz (offset 0) then unit normal xyz
// (offset 12) — bind it with a per-frame offset and two R32G32B32_SFLOAT attributes.
// joints() is float32 [max_batch, 127, 3].
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "body/model.h"
#include "body/params.h"
#include "runtime/buffer.h"
#include "runtime/device.h"
#include "runtime/recorder.h"

namespace vkg::render {

inline constexpr uint32_t kSkinnedVertexFloats = 6;

class GpuSkinning {
 public:
  // max_batch is clamped so that every buffer fits the device's storage-buffer range and
  // texel-buffer size; profile records GPU timestamps around each step (see timings()).
  GpuSkinning(Device& device, const body::Model& model, uint32_t max_batch = 128,
              bool profile = false);
  ~GpuSkinning();
  GpuSkinning(const GpuSkinning&) = delete;
  GpuSkinning& operator=(const GpuSkinning&) = delete;

  uint32_t max_batch() const { return max_batch_; }
  uint32_t vertex_count() const { return vertices_; }

  // Poses frames.size() <= max_batch() frames into vertices() and joints(); their first
  // frames.size() entries are valid until the next call.
  void skin(std::span<const body::FrameParams<double>> frames);

  // GPU time of each step of the last skin() call (empty unless profiling).
  std::vector<Recording::Timing> timings() const;

  const Buffer& vertices() const { return out_vertices_; }
  const Buffer& joints() const { return out_joints_; }
  // Frame-major float32 copies: positions [frames, V, 3], normals [frames, V, 3],
  // joints [frames, 127, 3].
  std::vector<float> download_positions(uint32_t frames) const;
  std::vector<float> download_normals(uint32_t frames) const;
  std::vector<float> download_joints(uint32_t frames) const;

 private:
  Recording& recording_for(uint32_t frames);

  Device& device_;
  bool profile_ = false;
  uint32_t last_batch_ = 0;
  uint32_t vertices_ = 0, max_batch_ = 0;
  uint32_t num_betas_ = 0;
  uint32_t shape_coeffs_ = 0;  // 1 + betas + expression
  uint32_t coeff_stride_ = 0;  // shape_coeffs_ + 486, padded to 4
  uint32_t row_stride_ = 0;    // 3V padded to 4
  uint32_t joint_stride_ = 0;  // 165 padded to 4
  uint32_t extra_points_ = 0;  // vertex joints + landmarks
  std::vector<float> host_coeffs_;

  Buffer basis_, joint_basis_, parents_, weight_offsets_, weights_, face_offsets_, vertex_faces_,
      extra_points_buffer_;
  Buffer coeffs_, poses_, translation_, rest_joints_, transforms_, posed_, positions_,
      out_vertices_, out_joints_;
  std::map<uint32_t, std::unique_ptr<Recording>> recordings_;
};

}  // namespace vkg::render
