#pragma once
// A Recording collects dispatches, copies and fills, inserts the barriers they need from
// each buffer's last access, and encodes them once into a command buffer that can be
// submitted any number of times. Two reads of one buffer need no barrier; read-after-write,
// write-after-read and write-after-write on overlapping ranges get one. Images (render
// target attachments) are tracked the same way, and each barrier before a command that
// needs an image in another layout also transitions it; the first use of an image in a
// recording transitions it from VK_IMAGE_LAYOUT_UNDEFINED (its old contents are dropped).
#include <vulkan/vulkan.h>

#include <array>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "runtime/buffer.h"
#include "runtime/graphics_pipeline.h"
#include "runtime/image.h"
#include "runtime/pipeline.h"
#include "runtime/render_pass.h"

namespace vkg {

class Device;

// The bytes of a buffer that one binding (or a copy/fill) touches. Shaders always see the
// whole buffer and index it with element offsets from push constants; the range tells the
// recorder what is read or written, so that disjoint slices of one buffer need no barrier.
struct BufferRange {
  BufferRange(const Buffer& b)
      : buffer(&b), offset(0), size(b.size()) {}  // NOLINT: implicit by design
  BufferRange(const Buffer& b, VkDeviceSize off, VkDeviceSize bytes)
      : buffer(&b), offset(off), size(bytes) {}
  const Buffer* buffer;
  VkDeviceSize offset;
  VkDeviceSize size;
};

struct Groups {
  uint32_t x = 1, y = 1, z = 1;
};

class Recording;

// One submission of a Recording. wait() blocks until the GPU has finished it (with the
// VKG_GPU_TIMEOUT hang check); done() asks without blocking. A ticket outlived by its
// recording must not be used.
class Ticket {
 public:
  void wait() const;
  bool done() const;

 private:
  friend class Recording;
  Ticket(Recording& rec, uint64_t serial) : recording_(&rec), serial_(serial) {}
  Recording* recording_;
  uint64_t serial_;
};

class Recording {
 public:
  explicit Recording(Device& device, bool profile = false);
  // Waits for a submission still in flight; if it never completes, its objects are left
  // alive rather than destroyed under the GPU's feet.
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  void dispatch(const Pipeline& pipeline, std::span<const BufferRange> buffers, Groups groups,
                const void* push = nullptr, uint32_t push_bytes = 0, std::string label = {});
  template <typename Push>
  void dispatch(const Pipeline& pipeline, std::initializer_list<BufferRange> buffers, Groups groups,
                const Push& push, std::string label = {}) {
    dispatch(pipeline, std::span<const BufferRange>(buffers.begin(), buffers.size()), groups, &push,
             sizeof(Push), std::move(label));
  }
  void copy(const Buffer& src, const Buffer& dst, VkDeviceSize bytes, VkDeviceSize src_offset = 0,
            VkDeviceSize dst_offset = 0);
  // Fills with a repeated 32-bit word (0 for zeroing; float bits for a float fill).
  void fill(const Buffer& dst, uint32_t word, VkDeviceSize offset = 0,
            VkDeviceSize bytes = VK_WHOLE_SIZE);

  // One render pass over `target`: clears colour to `clear_colour` and depth to 1, then draws
  // the triangles listed in `indices` (uint32, three per triangle). There are no vertex
  // buffers: the vertex shader pulls its data from `buffers` at gl_VertexIndex. `area`
  // (default: the whole target) is the render area and the scissor: clears, drawing and the
  // MSAA resolve touch only it, and what lies outside it in every attachment is undefined.
  void draw(const RenderTarget& target, const GraphicsPipeline& pipeline,
            std::span<const BufferRange> buffers, const Buffer& indices,
            std::array<float, 4> clear_colour, std::string label = {},
            std::optional<VkRect2D> area = {});
  // Copies a single-sampled colour image into `dst` at `dst_offset`, rows tightly packed.
  void copy(const Image& src, const Buffer& dst, VkDeviceSize dst_offset = 0);
  // Copies the `region` of a single-sampled colour image into `dst` laid out as the whole
  // image (texel (x, y) at dst_offset + (y * width + x) * texel bytes); the rest of `dst`
  // is left as it is.
  void copy(const Image& src, VkRect2D region, const Buffer& dst, VkDeviceSize dst_offset = 0);
  // Transfers recorded into the recording, so a step needs no blocking staging submit per
  // buffer on a discrete GPU. upload() gives host memory that every replay copies into
  // `dst` at this point: write it before start(). download() gives a host buffer that holds
  // `src`'s bytes as they were at this point, readable once the replay's ticket is waited for.
  // Both live as long as the recording. bytes = VK_WHOLE_SIZE means up to the buffer's end.
  std::span<std::byte> upload(const Buffer& dst, VkDeviceSize offset = 0,
                              VkDeviceSize bytes = VK_WHOLE_SIZE);
  const Buffer& download(const Buffer& src, VkDeviceSize offset = 0,
                         VkDeviceSize bytes = VK_WHOLE_SIZE);

  // A device buffer of `bytes` that lives as long as this recording: room for what an op
  // passes between its own dispatches (tracked like any other buffer, so reuse is safe).
  const Buffer& scratch(VkDeviceSize bytes);

  // Encodes on first use and submits without waiting: the host can prepare the next step
  // (e.g. write the next batch into another input buffer) while this one runs. Every call
  // replays the same commands; a recording runs once at a time, so starting it again before
  // its previous submission finished is an error (double-buffer with two recordings).
  [[nodiscard]] Ticket start();
  // start() and wait for it.
  void submit() { start().wait(); }

  size_t barrier_count() const { return barriers_; }
  size_t dispatch_count() const { return dispatches_; }
  size_t command_count() const { return ops_.size(); }
  bool profiling() const { return profile_; }
  Device& device() const { return device_; }

  struct Timing {
    std::string label;
    double milliseconds;
  };
  // GPU time of each command in the last submit (empty unless profiling).
  std::vector<Timing> timings() const;

 private:
  enum class Stage : uint8_t { Compute, Transfer, Graphics };
  struct Access {
    VkBuffer buffer;
    VkDeviceSize begin, end;
    bool write;
    Stage stage;
  };
  struct ImageUse {
    const Image* image;
    VkImageLayout layout;
    bool write;
    Stage stage;
  };
  struct ImageAccess {
    VkImage image;
    bool write;
    Stage stage;
  };
  enum class Kind { Dispatch, Copy, Fill, Draw, CopyImage };
  struct Op {
    Kind kind;
    bool barrier_before = false;
    VkPipelineStageFlags src_stages = 0, dst_stages = 0;
    std::string label;
    // dispatch
    const Pipeline* pipeline = nullptr;
    VkDescriptorSet set = VK_NULL_HANDLE;
    std::array<uint8_t, 128> push{};
    uint32_t push_bytes = 0;
    Groups groups;
    // copy / fill
    VkBuffer src = VK_NULL_HANDLE, dst = VK_NULL_HANDLE;
    VkDeviceSize src_offset = 0, dst_offset = 0, bytes = 0;
    uint32_t word = 0;
    // draw
    const GraphicsPipeline* graphics = nullptr;
    const RenderTarget* target = nullptr;
    VkBuffer indices = VK_NULL_HANDLE;
    uint32_t index_count = 0;
    std::array<float, 4> clear{};
    // draw: the render area; image copy: the region copied
    VkRect2D area{};
    // image copy (into dst at dst_offset)
    const Image* src_image = nullptr;
    // layout transitions done by the barrier before this command
    std::vector<VkImageMemoryBarrier> image_barriers;
  };

  friend class Ticket;
  void wait(uint64_t serial);
  bool finished(uint64_t serial);
  void mark_completed();
  void track(Op& op, const std::vector<Access>& accesses, const std::vector<ImageUse>& images = {});
  VkDescriptorSet allocate_set(VkDescriptorSetLayout layout);
  void encode();
  void encode_draw(const Op& op);

  Device& device_;
  bool profile_;
  std::vector<Op> ops_;
  std::vector<Access> pending_;  // accesses since the last barrier
  std::vector<ImageAccess> pending_images_;
  std::map<VkImage, VkImageLayout> layouts_;  // each image's layout at the end so far
  std::vector<VkDescriptorPool> pools_;
  std::vector<std::unique_ptr<Buffer>> scratch_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  bool encoded_ = false;
  uint64_t submitted_ = 0;  // serial of the latest submission
  uint64_t completed_ = 0;  // serial of the latest one seen finished

  size_t barriers_ = 0;
  size_t dispatches_ = 0;
};

}  // namespace vkg
