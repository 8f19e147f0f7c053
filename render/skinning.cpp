#include "render/skinning.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "body/joint_map.h"
#include "runtime/gemm.h"
#include "runtime/pipeline.h"

namespace vkg::render {
namespace {

using body::kJoints;
using body::kPoseFeatures;

uint32_t pad4(uint32_t n) {
  return (n + 3) / 4 * 4;
}

uint32_t float_bits(float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  return bits;
}

// Rows [v_template; shapedirs columns; posedirs columns; zero padding] over 3V (+ padding)
// columns, so that one GEMM row [1 | betas | expression | pose feature] gives v_posed.
std::vector<float> blend_basis(const body::Model& m, uint32_t rows, uint32_t columns) {
  const size_t n3 = size_t(m.num_vertices) * 3;
  const int L = m.num_shape_coefficients();
  std::vector<float> basis(size_t(rows) * columns, 0.0f);
  for (size_t r = 0; r < n3; ++r) {
    basis[r] = float(m.v_template[r]);
    for (int l = 0; l < L; ++l) basis[size_t(1 + l) * columns + r] = float(m.shapedirs[r * L + l]);
    const float* pose = m.posedirs.data() + r * kPoseFeatures;
    for (int q = 0; q < kPoseFeatures; ++q) basis[size_t(1 + L + q) * columns + r] = pose[q];
  }
  return basis;
}

// J_regressor applied to the template (row 0) and to each blend shape (rows 1..L).
std::vector<float> joint_basis(const body::Model& m, uint32_t columns) {
  const int L = m.num_shape_coefficients();
  const size_t V = size_t(m.num_vertices);
  std::vector<double> sum(size_t(1 + L) * columns, 0.0);
  for (int j = 0; j < kJoints; ++j)
    for (size_t v = 0; v < V; ++v) {
      double w = m.j_regressor[size_t(j) * V + v];
      if (w == 0.0) continue;
      for (int c = 0; c < 3; ++c) {
        size_t r = 3 * v + c;
        sum[3 * j + c] += w * m.v_template[r];
        for (int l = 0; l < L; ++l)
          sum[size_t(1 + l) * columns + 3 * j + c] += w * m.shapedirs[r * L + l];
      }
    }
  return std::vector<float>(sum.begin(), sum.end());
}

// Compressed rows: offsets [V + 1] and (joint, weight, 0, 0) per non-zero weight.
void weight_lists(const body::Model& m, std::vector<uint32_t>& offsets,
                  std::vector<float>& entries) {
  offsets.assign(1, 0);
  for (int v = 0; v < m.num_vertices; ++v) {
    for (int j = 0; j < kJoints; ++j) {
      float w = float(m.weights[size_t(v) * kJoints + j]);
      if (w == 0.0f) continue;
      entries.insert(entries.end(), {float(j), w, 0.0f, 0.0f});
    }
    offsets.push_back(uint32_t(entries.size() / 4));
  }
}

// The faces around each vertex, in face order, each as its corners (a, b, c, unused) so
// that the normals kernel reads one texel per face instead of chasing a face index. Vertex
// ids are stored as floats, exact below 2^24.
void vertex_face_lists(const body::Model& m, std::vector<uint32_t>& offsets,
                       std::vector<float>& corners) {
  offsets.assign(size_t(m.num_vertices) + 1, 0);
  for (uint32_t v : m.faces) ++offsets[v + 1];
  for (size_t v = 0; v < size_t(m.num_vertices); ++v) offsets[v + 1] += offsets[v];
  corners.assign(m.faces.size() * 4, 0.0f);
  std::vector<uint32_t> next(offsets.begin(), offsets.end() - 1);
  for (size_t i = 0; i < m.faces.size(); ++i) {
    float* slot = corners.data() + 4 * size_t(next[m.faces[i]]++);
    for (int k = 0; k < 3; ++k) slot[k] = float(m.faces[(i / 3) * 3 + k]);
  }
}

// Joints 55..126 as three vertex ids and three weights each.
std::vector<uint32_t> extra_point_table(const body::Model& m) {
  std::vector<uint32_t> table;
  for (int id : body::kVertexJointIds)
    table.insert(table.end(), {uint32_t(id), uint32_t(id), uint32_t(id), float_bits(1.0f), 0, 0});
  for (int k = 0; k < m.num_landmarks(); ++k) {
    const uint32_t* corners = m.faces.data() + 3 * size_t(m.landmark_faces[k]);
    table.insert(table.end(), {corners[0], corners[1], corners[2]});
    for (int q = 0; q < 3; ++q) table.push_back(float_bits(float(m.landmark_bary[3 * k + q])));
  }
  return table;
}

template <typename T>
Buffer upload(Device& device, const std::vector<T>& values) {
  return Buffer::of<T>(device, std::span<const T>(values));
}

}  // namespace

GpuSkinning::GpuSkinning(Device& device, const body::Model& model, uint32_t max_batch, bool profile)
    : device_(device), profile_(profile), vertices_(uint32_t(model.num_vertices)) {
  num_betas_ = uint32_t(model.num_betas);
  shape_coeffs_ = uint32_t(1 + model.num_shape_coefficients());
  coeff_stride_ = pad4(shape_coeffs_ + kPoseFeatures);
  row_stride_ = pad4(3 * vertices_);
  joint_stride_ = pad4(3 * kJoints);
  const uint64_t per_frame = uint64_t(vertices_) * kSkinnedVertexFloats * 4;
  const uint64_t range = device.info().max_storage_buffer_range;
  // v_posed is the largest per-frame buffer read through a texel view.
  const uint64_t texels = device.info().max_texel_buffer_elements;
  max_batch_ = uint32_t(
      std::clamp<uint64_t>(std::min({uint64_t(max_batch), range / per_frame, texels / row_stride_}),
                           1, max_batch ? max_batch : 1));

  basis_ = upload(device, blend_basis(model, coeff_stride_, row_stride_));
  joint_basis_ = upload(device, joint_basis(model, joint_stride_));
  std::vector<int32_t> parents(model.parents.begin(), model.parents.end());
  parents_ = upload(device, parents);
  std::vector<uint32_t> offsets;
  std::vector<float> entries;
  weight_lists(model, offsets, entries);
  weight_offsets_ = upload(device, offsets);
  weights_ = upload(device, entries);
  if (vertices_ >= (1u << 24)) throw std::invalid_argument("skinning: more than 2^24 vertices");
  std::vector<uint32_t> face_offsets;
  std::vector<float> vertex_faces;
  vertex_face_lists(model, face_offsets, vertex_faces);
  face_offsets_ = upload(device, face_offsets);
  vertex_faces_ = upload(device, vertex_faces);
  std::vector<uint32_t> extra = extra_point_table(model);
  extra_points_ = uint32_t(extra.size() / 6);
  extra_points_buffer_ = upload(device, extra);

  const uint64_t B = max_batch_;
  coeffs_ = Buffer(device, B * coeff_stride_ * 4);
  poses_ = Buffer(device, B * body::kFullPose * 4);
  translation_ = Buffer(device, B * 3 * 4);
  rest_joints_ = Buffer(device, B * joint_stride_ * 4);
  transforms_ = Buffer(device, B * kJoints * 12 * 4);
  posed_ = Buffer(device, B * row_stride_ * 4);
  positions_ = Buffer(device, B * vertices_ * 16);
  out_vertices_ = Buffer(device, B * per_frame);
  out_joints_ = Buffer(device, B * body::kAllJoints * 3 * 4);
  host_coeffs_.assign(size_t(B) * coeff_stride_, 0.0f);
}

GpuSkinning::~GpuSkinning() = default;

Recording& GpuSkinning::recording_for(uint32_t frames) {
  auto& slot = recordings_[frames];
  if (slot) return *slot;
  slot = std::make_unique<Recording>(device_, profile_);
  Recording& rec = *slot;
  PipelineCache& pipelines = device_.pipelines();

  GemmShape joints{frames, joint_stride_, shape_coeffs_};
  joints.lda = coeff_stride_;
  record_gemm(rec, joints, coeffs_, joint_basis_, rest_joints_, "skin: rest joints");

  struct ChainPush {
    uint32_t frames, joint_stride, coeff_stride, feature_offset;
  } chain{frames, joint_stride_, coeff_stride_, shape_coeffs_};
  const Pipeline& chain_pipeline =
      pipelines.get({"skin_chain.comp",
                     {Binding::Read, Binding::Read, Binding::Read, Binding::Read, Binding::Write,
                      Binding::Write, Binding::Write},
                     {},
                     sizeof(ChainPush)});
  rec.dispatch(chain_pipeline,
               {poses_, rest_joints_, translation_, parents_, coeffs_, transforms_, out_joints_},
               {(frames + 63) / 64}, chain, "skin: kinematic chain");

  GemmShape blend{frames, row_stride_, coeff_stride_};
  record_gemm(rec, blend, coeffs_, basis_, posed_, "skin: blend shapes");

  const Groups per_vertex{(vertices_ + 63) / 64, frames};
  struct VertexPush {
    uint32_t vertex_count, row_stride;
  } vertex_push{vertices_, row_stride_};
  const Pipeline& skin_pipeline =
      pipelines.get({"skin_vertices.comp",
                     {Binding::TexelFloat, Binding::TexelFloat4, Binding::Read,
                      Binding::TexelFloat4, Binding::TexelFloat, Binding::Write},
                     {},
                     sizeof(VertexPush)});
  rec.dispatch(skin_pipeline,
               {posed_, transforms_, weight_offsets_, weights_, translation_, positions_},
               per_vertex, vertex_push, "skin: blend skinning");

  struct NormalPush {
    uint32_t vertex_count;
  } normal_push{vertices_};
  const Pipeline& normal_pipeline =
      pipelines.get({"skin_normals.comp",
                     {Binding::TexelFloat4, Binding::Read, Binding::TexelFloat4, Binding::Write},
                     {},
                     sizeof(NormalPush)});
  rec.dispatch(normal_pipeline, {positions_, face_offsets_, vertex_faces_, out_vertices_},
               per_vertex, normal_push, "skin: normals");

  struct JointPush {
    uint32_t vertex_count, point_count, first_joint;
  } joint_push{vertices_, extra_points_, uint32_t(body::kFirstVertexJoint)};
  const Pipeline& joint_pipeline =
      pipelines.get({"skin_joints.comp",
                     {Binding::TexelFloat4, Binding::Read, Binding::Read, Binding::Write},
                     {},
                     sizeof(JointPush)});
  rec.dispatch(joint_pipeline, {positions_, extra_points_buffer_, translation_, out_joints_},
               {(extra_points_ + 63) / 64, frames}, joint_push, "skin: vertex joints");
  return rec;
}

void GpuSkinning::skin(std::span<const body::FrameParams<double>> frames) {
  const uint32_t T = uint32_t(frames.size());
  if (T == 0) return;
  if (T > max_batch_)
    throw std::invalid_argument("skinning: " + std::to_string(T) + " frames exceed the batch of " +
                                std::to_string(max_batch_));
  std::vector<float> poses(size_t(T) * body::kFullPose), translation(size_t(T) * 3);
  for (uint32_t t = 0; t < T; ++t) {
    const auto& f = frames[t];
    float* row = host_coeffs_.data() + size_t(t) * coeff_stride_;
    row[0] = 1.0f;
    const size_t betas = num_betas_;
    if (f.betas.size() != betas || f.expression.size() != shape_coeffs_ - 1 - betas)
      throw std::invalid_argument(
          "skinning: frame " + std::to_string(t) + " has " + std::to_string(f.betas.size()) +
          " betas and " + std::to_string(f.expression.size()) +
          " expression coefficients, the model uses " + std::to_string(betas) + " and " +
          std::to_string(shape_coeffs_ - 1 - betas));
    for (size_t l = 0; l < f.betas.size(); ++l) row[1 + l] = float(f.betas[l]);
    for (size_t l = 0; l < f.expression.size(); ++l) row[1 + betas + l] = float(f.expression[l]);
    const auto pose = body::to_full_pose(f);
    std::copy(pose.begin(), pose.end(), poses.begin() + size_t(t) * body::kFullPose);
    for (int c = 0; c < 3; ++c) translation[3 * t + c] = float(f.translation[c]);
  }
  coeffs_.upload(host_coeffs_.data(), uint64_t(T) * coeff_stride_ * 4);
  poses_.upload(poses.data(), poses.size() * 4);
  translation_.upload(translation.data(), translation.size() * 4);
  recording_for(T).submit();
  last_batch_ = T;
}

std::vector<Recording::Timing> GpuSkinning::timings() const {
  auto it = recordings_.find(last_batch_);
  return it == recordings_.end() ? std::vector<Recording::Timing>{} : it->second->timings();
}

std::vector<float> GpuSkinning::download_positions(uint32_t frames) const {
  std::vector<float> all(size_t(frames) * vertices_ * kSkinnedVertexFloats);
  out_vertices_.download(all.data(), all.size() * 4);
  std::vector<float> out(size_t(frames) * vertices_ * 3);
  for (size_t i = 0; i < out.size() / 3; ++i)
    std::copy_n(all.begin() + i * kSkinnedVertexFloats, 3, out.begin() + i * 3);
  return out;
}

std::vector<float> GpuSkinning::download_normals(uint32_t frames) const {
  std::vector<float> all(size_t(frames) * vertices_ * kSkinnedVertexFloats);
  out_vertices_.download(all.data(), all.size() * 4);
  std::vector<float> out(size_t(frames) * vertices_ * 3);
  for (size_t i = 0; i < out.size() / 3; ++i)
    std::copy_n(all.begin() + i * kSkinnedVertexFloats + 3, 3, out.begin() + i * 3);
  return out;
}

std::vector<float> GpuSkinning::download_joints(uint32_t frames) const {
  std::vector<float> out(size_t(frames) * body::kAllJoints * 3);
  out_joints_.download(out.data(), out.size() * 4);
  return out;
}

}  // namespace vkg::render
