#pragma once
// RGBA8 frames to yuv420p on the GPU (shaders/rgba_to_yuv420.comp; BT.601, limited range,
// as swscale converts an RGB input by default): what the encoder takes, in 1.5 bytes a pixel
// instead of 4, so the readback, the pipe to ffmpeg and its own conversion shrink.
#include <cstdint>

#include "render/camera.h"
#include "runtime/device.h"
#include "runtime/recorder.h"

namespace vkg::render {

// Sizes the GPU converts: a width that is a multiple of 8 (every row of the three planes on
// whole 32-bit words) and an even height. Others go to the encoder as RGBA.
inline bool gpu_yuv420_size(uint32_t width, uint32_t height) {
  return width > 0 && height > 0 && width % 8 == 0 && height % 2 == 0;
}

// The sizes above whose RGBA frame `device` can bind whole (its storage buffer range: 128 MiB
// on lavapipe, so 8192x8192 goes as RGBA instead of failing mid-render).
inline bool gpu_yuv420_size(const DeviceInfo& device, uint32_t width, uint32_t height) {
  return gpu_yuv420_size(width, height) &&
         uint64_t(width) * height * 4 <= device.max_storage_buffer_range;
}

// Records the conversion of the pixels of `area` of the width x height RGBA8 frame `src`
// (packed texels, rows tightly packed) into the yuv420p frame `dst`
// (reference::yuv420_bytes), in whole 8x2 blocks: the area grown to 8-pixel columns and
// pairs of rows (src must hold the whole frame); the rest of dst is left as it is. Throws
// std::invalid_argument for a size gpu_yuv420_size refuses, an area leaving the frame or
// ranges too small.
void record_rgba_to_yuv420(Recording& rec, const BufferRange& src, const BufferRange& dst,
                           uint32_t width, uint32_t height, PixelRect area);

}  // namespace vkg::render
