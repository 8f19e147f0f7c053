#pragma once
// The offscreen rasterizer: draws frames of the GPU skinning's output (no CPU round trip)
// with mesh.vert/mesh.frag into a colour + depth target (multisampled and resolved for the
// shaded pass), and copies each frame into one of a ring of host-visible buffers. Each ring
// slot has its own recording (render pass + image copy, and with `yuv420` the conversion of
// the copied frame to yuv420p for the encoder; encoded once) and its own per-frame block, so
// the host can read slot k while the GPU renders into slot k+1.
//
// Passes: shaded (RGBA8, display-encoded; alpha is the body's coverage, 0 on the background)
// and the conditioning maps for neural renderers, float RGBA32 without multisampling: unit
// camera-space normals, camera-space depth in metres, part labels (the joint with the
// vertex's largest skinning weight); alpha 1 on the body, 0 on the background (all zero).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "body/model.h"
#include "render/camera.h"
#include "runtime/buffer.h"
#include "runtime/device.h"
#include "runtime/graphics_pipeline.h"
#include "runtime/image.h"
#include "runtime/recorder.h"
#include "runtime/render_pass.h"

namespace vkg::render {

// A square floor under the body (shaded pass only), with a soft contact shadow.
struct Floor {
  Vec3 centre{}, u{1, 0, 0}, v{0, 0, -1};  // unit axes in the floor, u x v pointing up
  double half = 1.5;                       // half the side, metres
  std::array<float, 3> colour{0.86f, 0.86f, 0.88f};
  std::array<Vec3, 4> corners() const;
};

enum class Pass : uint32_t { Shaded = 0, Normal = 1, Depth = 2, Parts = 3 };
Pass parse_pass(const std::string& name);  // "shaded" | "normal" | "depth" | "parts"

struct RasterOptions {
  uint32_t width = 1080, height = 1080;
  uint32_t msaa = 4;  // shaded pass only; clamped to what the device supports
  Pass pass = Pass::Shaded;
  std::array<float, 3> colour{0.70f, 0.72f, 0.78f};   // material, display-encoded
  std::array<float, 3> background{1.0f, 1.0f, 1.0f};  // shaded pass, display-encoded
  uint32_t ring = 2;                                  // readback slots
  // Shaded pass: each frame also converted to yuv420p on the GPU for the encoder (sizes that
  // render/yuv420.h's gpu_yuv420_size accepts).
  bool yuv420 = false;
  std::optional<Floor> floor;  // shaded pass only
};

// Each vertex's label: the joint with its largest skinning weight (ties: the lower joint).
std::vector<uint32_t> part_labels(const body::Model& model);

class Rasterizer {
 public:
  // `vertices` is GpuSkinning::vertices() (float32 [batch, V, 6]) of `model` and `joints`
  // GpuSkinning::joints() (needed for the floor's shadow); they must outlive the rasterizer.
  Rasterizer(Device& device, const body::Model& model, const Buffer& vertices,
             RasterOptions options, const Buffer* joints = nullptr);
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  // Limits the frames rendered from now on to `area` (what their triangles can touch, e.g.
  // covered_pixels() of their vertices and the floor's corners), grown to the render pass's
  // granularity; an empty area means a frame of background only. Pixels outside it read
  // as the background, exactly as a whole-image render gives them, and clears, the MSAA
  // resolve and the copy-out cost in proportion to the area. The whole image by default.
  // A slot's recording is re-encoded when it next renders with a different area.
  void restrict_to(PixelRect area);
  // Renders frame `frame` of the skinned batch seen by `camera` into ring slot `slot` and
  // waits for it.
  void render(uint32_t slot, uint32_t frame, const Camera& camera);
  // The slot's image, rows top to bottom: RGBA8 (shaded) or 4 float32 per pixel.
  std::span<const std::byte> pixels(uint32_t slot) const;
  // The slot's frame as yuv420p (options().yuv420 only): the Y plane, then U and V.
  std::span<const std::byte> yuv420(uint32_t slot) const;
  // The same bytes, for a host that patches a few pixels before they go out (the mark); the
  // next render into the slot converts its rows afresh.
  std::span<std::byte> yuv420(uint32_t slot);

  const RasterOptions& options() const { return options_; }
  uint32_t samples() const { return uint32_t(samples_); }
  uint32_t ring_size() const { return uint32_t(slots_.size()); }
  uint32_t bytes_per_pixel() const { return options_.pass == Pass::Shaded ? 4 : 16; }

 private:
  struct Slot {
    Buffer frame;     // the MeshFrame block, host-written before each submit
    Buffer readback;  // the copied-out image (the background outside `area`)
    Buffer yuv;       // options_.yuv420: the readback converted (the background outside `area`)
    std::unique_ptr<Recording> recording;
    VkRect2D area{};  // what the recording renders and copies
  };
  // Encodes the slot's recording for area_ and fills its readback with the background.
  void record(Slot& slot);

  Device& device_;
  RasterOptions options_;
  uint32_t vertex_count_;
  uint32_t frames_ = 0;  // frames the vertex buffer holds
  VkSampleCountFlagBits samples_;
  Buffer corners_, parts_;  // the face list (index buffer; + the floor), per-vertex labels
  Buffer no_joints_;        // bound in place of the joints when there is no floor
  const Buffer& vertices_;
  const Buffer* joints_;
  std::array<float, 4> clear_{};  // the clear colour
  VkRect2D area_{};               // what frames render from now on
  std::unique_ptr<Image> colour_, resolve_, depth_;
  std::unique_ptr<RenderTarget> target_;
  std::unique_ptr<GraphicsPipeline> pipeline_;
  std::vector<Slot> slots_;
};

}  // namespace vkg::render
