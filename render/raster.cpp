#include "render/raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "body/joint_map.h"
#include "render/reference/yuv420.h"
#include "render/skinning.h"
#include "render/yuv420.h"

namespace vkg::render {
namespace {

// The C++ mirror of shaders/common/mesh_frame.glsl (std430).
struct MeshFrame {
  float rotation[3][4];
  float translation[4];
  float intrinsics[4];
  float viewport[4];
  float colour[4];
  uint32_t offsets[4];
  float floor_centre[4];
  float floor_u[4];
  float floor_v[4];
  float floor_colour[4];
};
static_assert(sizeof(MeshFrame) == 192, "MeshFrame must match mesh_frame.glsl");

MeshFrame frame_block(const Camera& c, uint32_t frame, uint32_t vertex_count,
                      const RasterOptions& options) {
  const std::array<float, 3>& colour = options.colour;
  MeshFrame f{};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) f.rotation[r][k] = float(c.rotation[3 * r + k]);
  for (int k = 0; k < 3; ++k) f.translation[k] = float(c.translation[k]);
  f.intrinsics[0] = float(c.fx);
  f.intrinsics[1] = float(c.fy);
  f.intrinsics[2] = float(c.cx);
  f.intrinsics[3] = float(c.cy);
  f.viewport[0] = float(c.width);
  f.viewport[1] = float(c.height);
  f.viewport[2] = float(c.near);
  f.viewport[3] = float(c.far);
  for (int k = 0; k < 3; ++k) f.colour[k] = colour[k];
  f.offsets[0] = frame * vertex_count;
  f.offsets[1] = frame * uint32_t(body::kAllJoints);
  f.offsets[2] = vertex_count;
  if (const auto& floor = options.floor) {
    for (int k = 0; k < 3; ++k) {
      f.floor_centre[k] = float(floor->centre[k]);
      f.floor_u[k] = float(floor->u[k]);
      f.floor_v[k] = float(floor->v[k]);
      f.floor_colour[k] = floor->colour[k];
    }
    f.floor_centre[3] = float(floor->half);
  }
  return f;
}

}  // namespace

std::array<Vec3, 4> Floor::corners() const {
  std::array<Vec3, 4> out;
  const double s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 3; ++k) out[c][k] = centre[k] + half * (s[c][0] * u[k] + s[c][1] * v[k]);
  return out;
}

Pass parse_pass(const std::string& name) {
  if (name == "shaded") return Pass::Shaded;
  if (name == "normal") return Pass::Normal;
  if (name == "depth") return Pass::Depth;
  if (name == "parts") return Pass::Parts;
  throw std::invalid_argument("unknown pass '" + name + "' (shaded, normal, depth or parts)");
}

std::vector<uint32_t> part_labels(const body::Model& model) {
  std::vector<uint32_t> labels(size_t(model.num_vertices));
  for (size_t v = 0; v < labels.size(); ++v) {
    const double* w = &model.weights[v * body::kJoints];
    uint32_t best = 0;
    for (uint32_t j = 1; j < uint32_t(body::kJoints); ++j)
      if (w[j] > w[best]) best = j;
    labels[v] = best;
  }
  return labels;
}

Rasterizer::Rasterizer(Device& device, const body::Model& model, const Buffer& vertices,
                       RasterOptions options, const Buffer* joints)
    : device_(device),
      options_(options),
      vertex_count_(uint32_t(model.num_vertices)),
      vertices_(vertices),
      joints_(joints) {
  if (options_.width == 0 || options_.height == 0 || options_.ring == 0)
    throw std::invalid_argument("Rasterizer: empty size or ring");
  frames_ = uint32_t(vertices.size() / (VkDeviceSize(vertex_count_) * kSkinnedVertexFloats * 4));
  if (frames_ == 0)
    throw std::invalid_argument("Rasterizer: vertex buffer smaller than one frame of the model");
  bool shaded = options_.pass == Pass::Shaded;
  samples_ = shaded ? supported_samples(device, options_.msaa) : VK_SAMPLE_COUNT_1_BIT;
  VkFormat format = shaded ? VK_FORMAT_R8G8B8A8_UNORM : VK_FORMAT_R32G32B32A32_SFLOAT;

  if (!shaded) options_.floor.reset();
  if (!shaded) options_.yuv420 = false;
  if (options_.yuv420 && !gpu_yuv420_size(options_.width, options_.height))
    throw std::invalid_argument(
        "Rasterizer: yuv420p frames need a width that is a multiple of 8 and an even height");
  if (options_.floor && !joints)
    throw std::invalid_argument("Rasterizer: the floor's shadow needs the skinned joints");
  std::vector<uint32_t> corners = model.faces;
  if (options_.floor)
    for (uint32_t c : {0u, 1u, 2u, 0u, 2u, 3u}) corners.push_back(vertex_count_ + c);
  corners_ = Buffer::of(device, std::span<const uint32_t>(corners));
  if (!joints_) {
    no_joints_ = Buffer(device, 16);
    joints_ = &no_joints_;
  }
  std::vector<uint32_t> labels = part_labels(model);
  parts_ = Buffer::of(device, std::span<const uint32_t>(labels));

  uint32_t w = options_.width, h = options_.height;
  colour_ = std::make_unique<Image>(device, w, h, format, samples_);
  if (samples_ != VK_SAMPLE_COUNT_1_BIT) resolve_ = std::make_unique<Image>(device, w, h, format);
  depth_ = std::make_unique<Image>(device, w, h, VK_FORMAT_D32_SFLOAT, samples_);
  target_ = std::make_unique<RenderTarget>(device, *colour_, resolve_.get(), *depth_);
  pipeline_ = std::make_unique<GraphicsPipeline>(
      device, *target_,
      GraphicsPipelineDesc{"mesh.vert",
                           "mesh.frag",
                           {Binding::Read, Binding::Read, Binding::Read, Binding::Read},
                           {uint32_t(options_.pass), options_.floor ? 1u : 0u},
                           true});

  if (shaded) clear_ = {options_.background[0], options_.background[1], options_.background[2], 0};
  area_ = {{0, 0}, {w, h}};
  VkDeviceSize image_bytes = VkDeviceSize(w) * h * bytes_per_pixel();
  slots_.resize(options_.ring);
  for (Slot& s : slots_) {
    s.frame = Buffer(device, sizeof(MeshFrame), MemoryUse::Host);
    s.readback = Buffer(device, image_bytes, MemoryUse::Host);
    if (options_.yuv420)
      s.yuv = Buffer(device, (reference::yuv420_bytes(w, h) + 3) / 4 * 4, MemoryUse::Host);
  }
}

Rasterizer::~Rasterizer() = default;

void Rasterizer::restrict_to(PixelRect area) {
  uint32_t w = options_.width, h = options_.height;
  area.width = std::min(area.width, w - std::min(area.x, w));
  area.height = std::min(area.height, h - std::min(area.y, h));
  // A render pass needs a non-empty area: a background-only frame renders one corner cell.
  if (area.empty()) area = {0, 0, 1, 1};
  VkExtent2D g = target_->granularity();
  uint32_t x0 = area.x / g.width * g.width, y0 = area.y / g.height * g.height;
  uint32_t x1 = std::min(w, (area.x + area.width + g.width - 1) / g.width * g.width);
  uint32_t y1 = std::min(h, (area.y + area.height + g.height - 1) / g.height * g.height);
  area_ = {{int32_t(x0), int32_t(y0)}, {x1 - x0, y1 - y0}};
}

void Rasterizer::record(Slot& s) {
  s.recording.reset();
  s.recording = std::make_unique<Recording>(device_);
  s.recording->draw(*target_, *pipeline_, {{vertices_, parts_, s.frame, *joints_}}, corners_,
                    clear_, "raster", area_);
  s.recording->copy(target_->output(), area_, s.readback);
  uint32_t w = options_.width, h = options_.height;
  if (options_.yuv420)
    record_rgba_to_yuv420(*s.recording, s.readback, s.yuv, w, h,
                          {uint32_t(area_.offset.x), uint32_t(area_.offset.y), area_.extent.width,
                           area_.extent.height});
  s.area = area_;
  // The background as the clear writes it: RGBA8 UNORM rounds to nearest; float passes clear
  // to zero.
  auto* bytes = static_cast<std::byte*>(s.readback.data());
  if (options_.pass == Pass::Shaded) {
    uint8_t texel[4];
    for (int k = 0; k < 4; ++k)
      texel[k] = uint8_t(std::lround(std::clamp(clear_[size_t(k)], 0.0f, 1.0f) * 255.0f));
    uint32_t word;
    std::memcpy(&word, texel, 4);
    std::fill_n(reinterpret_cast<uint32_t*>(bytes), s.readback.size() / 4, word);
    if (options_.yuv420) {
      // The background's Y, U and V, from a 2x2 frame of it.
      uint32_t block[4] = {word, word, word, word};
      uint8_t yuv[6];
      reference::rgba_to_yuv420(block, 2, 2, {0, 0, 2, 2}, yuv);
      auto* planes = static_cast<uint8_t*>(s.yuv.data());
      size_t pixels = size_t(w) * h;
      std::fill_n(planes, pixels, yuv[0]);
      std::fill_n(planes + pixels, pixels / 4, yuv[4]);
      std::fill_n(planes + pixels + pixels / 4, pixels / 4, yuv[5]);
    }
  } else {
    std::memset(bytes, 0, size_t(s.readback.size()));
  }
}

void Rasterizer::render(uint32_t slot, uint32_t frame, const Camera& camera) {
  if (slot >= slots_.size()) throw std::out_of_range("Rasterizer: no such ring slot");
  if (camera.width != options_.width || camera.height != options_.height)
    throw std::invalid_argument("Rasterizer: the camera's image size differs from the target's");
  if (frame >= frames_)
    throw std::out_of_range("Rasterizer: frame " + std::to_string(frame) +
                            " is past the skinned batch of " + std::to_string(frames_));
  MeshFrame block = frame_block(camera, frame, vertex_count_, options_);
  Slot& s = slots_[slot];
  if (!s.recording || std::memcmp(&s.area, &area_, sizeof(area_)) != 0) record(s);
  s.frame.upload(&block, sizeof(block));
  s.recording->submit();
}

std::span<const std::byte> Rasterizer::yuv420(uint32_t slot) const {
  return const_cast<Rasterizer*>(this)->yuv420(slot);
}

std::span<std::byte> Rasterizer::yuv420(uint32_t slot) {
  if (!options_.yuv420) throw std::logic_error("Rasterizer: frames are not converted to yuv420p");
  Buffer& b = slots_.at(slot).yuv;
  return {static_cast<std::byte*>(b.data()),
          reference::yuv420_bytes(options_.width, options_.height)};
}

std::span<const std::byte> Rasterizer::pixels(uint32_t slot) const {
  const Buffer& b = slots_.at(slot).readback;
  return {static_cast<const std::byte*>(b.data()), size_t(b.size())};
}

}  // namespace vkg::render
