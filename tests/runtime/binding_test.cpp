// Each binding covers its own bytes (runtime/descriptors.h, binding_extent): tensors that share
// a buffer are separate bindings, so neither the recorder nor synchronization validation
// sees two kernels on disjoint tensors of one buffer touch the same bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "nn/ops/eltwise.h"
#include "runtime/fill.h"
#include "runtime/recorder.h"
#include "tests/common/test_device.h"

namespace vkg {
namespace {

using nn::Tensor;
using testing_support::device;

VkDeviceSize storage_alignment() {
  return std::max<VkDeviceSize>(device().info().min_storage_buffer_offset_alignment, 4);
}

bool on_cpu_driver() {
  return device().info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
}

VkDeviceSize texel_alignment() {
  return std::max<VkDeviceSize>(device().info().min_texel_buffer_offset_alignment, 16);
}

TEST(BindingExtent, AnAlignedStorageRangeBindsExactlyItsBytes) {
  Buffer b(device(), 4096);
  VkDeviceSize at = 4 * storage_alignment();
  BindingExtent e = binding_extent(device().info(), Binding::ReadWrite, {b, at, 40});
  EXPECT_EQ(e.begin, at);
  EXPECT_EQ(e.end, at + 40);
  EXPECT_EQ(binding_element_offset(device().info(), Binding::ReadWrite, {b, at, 40}), 0u);
}

TEST(BindingExtent, AnUnalignedRangeStartsAtTheAlignedByteBeforeIt) {
  Buffer b(device(), 4096);
  VkDeviceSize at = 4 * storage_alignment() + 12;  // three floats past an aligned byte
  BindingExtent e = binding_extent(device().info(), Binding::Read, {b, at, 40});
  EXPECT_EQ(e.begin, at / storage_alignment() * storage_alignment());
  EXPECT_LE(e.begin, at);
  EXPECT_EQ(e.end, at + 40);
  EXPECT_EQ(binding_element_offset(device().info(), Binding::Read, {b, at, 40}),
            uint32_t((at - e.begin) / 4));
}

TEST(BindingExtent, TexelBindingsSpanWholeTexelsAndKeepFourFloatAlignment) {
  Buffer b(device(), 4096);
  VkDeviceSize at = 2 * texel_alignment() + 20;  // five floats past an aligned byte
  BindingExtent one = binding_extent(device().info(), Binding::TexelFloat, {b, at, 36});
  EXPECT_EQ(one.begin % texel_alignment(), 0u);
  if (!on_cpu_driver()) {
    EXPECT_EQ(one.end, at + 36);
  }
  EXPECT_GE(one.end, at + 36);
  BindingExtent four = binding_extent(device().info(), Binding::TexelFloat4, {b, at, 36});
  EXPECT_EQ(four.begin % 16, 0u);
  EXPECT_EQ((four.end - four.begin) % 16, 0u);
  EXPECT_GE(four.end, at + 36);
  // The element offset keeps the tensor's position modulo 4, which 4-float fetches rely on.
  EXPECT_EQ(binding_element_offset(device().info(), Binding::TexelFloat4, {b, at, 36}) % 4,
            (at / 4) % 4);
}

TEST(BindingExtent, ALastPartialTexelIsInsideTheBuffer) {
  Buffer b(device(), 100);  // 25 floats: six whole 4-float texels and a quarter of one
  EXPECT_EQ(b.size(), 100u);
  EXPECT_GE(b.capacity(), 112u);
  BindingExtent e = binding_extent(device().info(), Binding::TexelFloat4, {b, 0, 100});
  EXPECT_EQ(e.begin, 0u);
  EXPECT_GE(e.end, 112u);
  EXPECT_LE(e.end, b.capacity());
}

// Lavapipe compiles a pipeline again for a buffer whose size is a power of two, or a view whose
// size has bits 8-15 all zero (runtime/buffer.h, descriptors.cpp): so neither happens.
TEST(BufferCapacity, IsAtLeast512BytesAndNeverAPowerOfTwo) {
  for (VkDeviceSize bytes : {0u, 4u, 100u, 496u, 512u, 4096u, 65536u, 65540u, 1048577u}) {
    VkDeviceSize held = Buffer::capacity(bytes);
    EXPECT_GE(held, std::max<VkDeviceSize>(bytes, 512)) << bytes;
    EXPECT_EQ(held % 16, 0u) << bytes;
    EXPECT_NE(held & (held - 1), 0u) << bytes;
    EXPECT_LE(held, std::max<VkDeviceSize>(bytes, 512) + 32) << bytes;
  }
}

TEST(BindingExtent, ACpuDriversTexelViewsAllTakeLavapipesSameVariant) {
  if (!on_cpu_driver()) GTEST_SKIP() << "views keep their tensor's size on a GPU";
  Buffer b(device(), 1 << 20);
  // Sizes whose bits 8-15 are zero: under 256 bytes, and 64 KiB plus a little.
  for (VkDeviceSize bytes : {4u, 36u, 252u, 65536u, 65540u, 131072u}) {
    for (Binding kind : {Binding::TexelFloat, Binding::TexelFloat4}) {
      BindingExtent e = binding_extent(device().info(), kind, {b, 64, bytes});
      EXPECT_GE(e.end, 64 + bytes);
      EXPECT_NE(((e.end - e.begin) >> 8) & 0xff, 0u) << bytes;
      EXPECT_LE(e.end - e.begin, bytes + 272) << bytes;
    }
  }
}

// Two kernels write the halves of one buffer with no barrier between them; a third reads one
// half (after the one barrier) while a fill rewrites the other, again with none. With
// VKG_VALIDATION=1 the layer, which judges by the bound bytes, reports no hazard; bound as
// whole buffers, the same recording gave SYNC-HAZARD-WRITE-AFTER-READ (the fill of high
// against the read of the buffer the barrier let through).
TEST(BindingRange, DisjointTensorsOfOneBufferNeedNoBarrierAndRaiseNoHazard) {
  Device& d = device();
  size_t errors_before = d.validation_errors();
  uint32_t half = uint32_t(storage_alignment() / 4) * 16;  // floats, a multiple of the alignment
  std::vector<float> values(half, -4.0f);
  Buffer x = Buffer::of<float>(d, values), out(d, 2 * half * 4), z(d, half * 4);
  Recording rec(d);
  Tensor low(out, {half}, 0), high(out, {half}, half);
  nn::record_leaky_relu(rec, Tensor(x, {half}), low, 0.5f);
  nn::record_leaky_relu(rec, Tensor(x, {half}), high, 0.25f);
  EXPECT_EQ(rec.barrier_count(), 0u);
  nn::record_leaky_relu(rec, low, Tensor(z, {half}), 1.0f);  // reads low: the barrier
  record_fill(rec, out, 9.0f, half, half);                   // rewrites high: none
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 1u);
  std::vector<float> got = out.download<float>(), copied = z.download<float>();
  EXPECT_EQ(got[0], -2.0f);
  EXPECT_EQ(got[half - 1], -2.0f);
  EXPECT_EQ(got[half], 9.0f);
  EXPECT_EQ(copied[half - 1], -2.0f);
  EXPECT_EQ(d.validation_errors(), errors_before) << "validation reported a hazard";
}

}  // namespace
}  // namespace vkg
