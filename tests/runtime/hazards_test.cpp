// The recorder's barrier decisions (runtime/hazards.h) on their own: no device, no Vulkan
// calls, just the accesses each command declares and the barrier the tracker asks for.
#include "runtime/hazards.h"

#include <gtest/gtest.h>

#include <vector>

namespace vkg {
namespace {

constexpr uint64_t kA = 1, kB = 2;               // buffers
constexpr uint64_t kColour = 10, kResolve = 11;  // images

BufferAccess read(uint64_t buffer, VkDeviceSize begin, VkDeviceSize end,
                  Stage stage = Stage::Compute) {
  return {buffer, begin, end, false, stage};
}
BufferAccess write(uint64_t buffer, VkDeviceSize begin, VkDeviceSize end,
                   Stage stage = Stage::Compute) {
  return {buffer, begin, end, true, stage};
}

// Adds one command with these accesses and uses.
std::optional<Barrier> add(HazardTracker& t, std::vector<BufferAccess> accesses,
                           std::vector<ImageUse> images = {}) {
  return t.add(accesses, images);
}

TEST(Hazards, TwoReadsNeedNoBarrier) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {read(kA, 0, 64)}));
  EXPECT_FALSE(add(t, {read(kA, 0, 64)}));
  EXPECT_FALSE(add(t, {read(kA, 0, 64, Stage::Transfer)}));
  EXPECT_EQ(t.barrier_count(), 0u);
}

TEST(Hazards, ReadAfterWriteGetsABarrier) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {write(kA, 0, 64)}));
  std::optional<Barrier> b = add(t, {read(kA, 0, 64)});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->src_stages, VkPipelineStageFlags(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT));
  EXPECT_EQ(b->src_access, VkAccessFlags(VK_ACCESS_SHADER_WRITE_BIT));
  EXPECT_EQ(b->dst_stages, kTrackedStages);
  EXPECT_EQ(b->dst_access, accesses_of(kTrackedStages));
  EXPECT_TRUE(b->transitions.empty());
  EXPECT_EQ(t.barrier_count(), 1u);
}

TEST(Hazards, WriteAfterReadGetsABarrier) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {read(kA, 0, 64)}));
  EXPECT_TRUE(add(t, {write(kA, 0, 64)}));
}

TEST(Hazards, WriteAfterWriteGetsABarrier) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {write(kA, 0, 64, Stage::Transfer)}));
  std::optional<Barrier> b = add(t, {write(kA, 0, 64, Stage::Transfer)});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->src_stages, VkPipelineStageFlags(VK_PIPELINE_STAGE_TRANSFER_BIT));
  EXPECT_EQ(b->src_access, VkAccessFlags(VK_ACCESS_TRANSFER_WRITE_BIT));
}

TEST(Hazards, AdjacentRangesOfOneBufferDoNotOverlap) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {write(kA, 0, 64)}));
  EXPECT_FALSE(add(t, {write(kA, 64, 128)}));  // begins where the first ends
  EXPECT_FALSE(add(t, {read(kA, 128, 132)}));
  EXPECT_EQ(t.barrier_count(), 0u);
}

TEST(Hazards, OneSharedByteIsAnOverlap) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {write(kA, 64, 128)}));
  EXPECT_TRUE(add(t, {read(kA, 0, 65)}));  // byte 64
  HazardTracker u;
  EXPECT_FALSE(add(u, {write(kA, 0, 64)}));
  EXPECT_TRUE(add(u, {read(kA, 63, 200)}));  // byte 63
}

TEST(Hazards, OtherBuffersNeverConflict) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {write(kA, 0, 64)}));
  EXPECT_FALSE(add(t, {write(kB, 0, 64)}));
  EXPECT_FALSE(add(t, {read(kB, 128, 256), write(kA, 64, 128)}));
}

TEST(Hazards, TransferAfterComputeWaitsOnTheComputeWrite) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {write(kA, 0, 256)}));  // a dispatch writes A
  // A copy reads A into B.
  std::optional<Barrier> b =
      add(t, {read(kA, 0, 256, Stage::Transfer), write(kB, 0, 256, Stage::Transfer)});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->src_stages, VkPipelineStageFlags(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT));
  EXPECT_EQ(b->src_access, VkAccessFlags(VK_ACCESS_SHADER_WRITE_BIT));
  EXPECT_TRUE(b->dst_stages & VK_PIPELINE_STAGE_TRANSFER_BIT);
  EXPECT_TRUE(b->dst_access & VK_ACCESS_TRANSFER_READ_BIT);
  EXPECT_TRUE(b->dst_access & VK_ACCESS_TRANSFER_WRITE_BIT);
}

TEST(Hazards, ABarrierWaitsOnEveryPendingStageAndForgetsThem) {
  HazardTracker t;
  EXPECT_FALSE(add(t, {write(kA, 0, 64)}));
  EXPECT_FALSE(add(t, {write(kB, 0, 64, Stage::Transfer)}));
  std::optional<Barrier> b = add(t, {read(kA, 0, 64)});
  ASSERT_TRUE(b);
  // Both pending commands are waited on, not just the one that wrote A: the barrier orders
  // everything before it, so later commands need not remember the fill of B.
  EXPECT_EQ(b->src_stages, VkPipelineStageFlags(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                                                VK_PIPELINE_STAGE_TRANSFER_BIT));
  EXPECT_EQ(b->src_access,
            VkAccessFlags(VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT));
  EXPECT_FALSE(add(t, {read(kB, 0, 64, Stage::Transfer)}));
  EXPECT_FALSE(add(t, {read(kA, 0, 64)}));
  // Only the reads since that barrier are pending now.
  b = add(t, {write(kA, 0, 4)});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->src_stages, VkPipelineStageFlags(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                                                VK_PIPELINE_STAGE_TRANSFER_BIT));
  EXPECT_EQ(t.barrier_count(), 2u);
}

TEST(Hazards, FirstUseOfAnImageTransitionsFromUndefined) {
  HazardTracker t;
  EXPECT_EQ(t.layout(kColour), VK_IMAGE_LAYOUT_UNDEFINED);
  std::optional<Barrier> b =
      add(t, {}, {{kColour, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, true, Stage::Graphics}});
  ASSERT_TRUE(b);
  // Nothing earlier in the recording to wait for: it waits on all commands, with no writes to
  // make available (the command buffer's opening barrier did that).
  EXPECT_EQ(b->src_stages, VkPipelineStageFlags(VK_PIPELINE_STAGE_ALL_COMMANDS_BIT));
  EXPECT_EQ(b->src_access, 0u);
  ASSERT_EQ(b->transitions.size(), 1u);
  EXPECT_EQ(b->transitions[0].image, kColour);
  EXPECT_EQ(b->transitions[0].from, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(b->transitions[0].to, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(t.layout(kColour), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
}

TEST(Hazards, ReadingAnImageTwiceInOneLayoutNeedsOneTransition) {
  HazardTracker t;
  ImageUse copy_out{kResolve, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, false, Stage::Transfer};
  std::optional<Barrier> b = add(t, {write(kA, 0, 64, Stage::Transfer)}, {copy_out});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->transitions.size(), 1u);
  EXPECT_FALSE(add(t, {write(kB, 0, 64, Stage::Transfer)}, {copy_out}));
}

TEST(Hazards, WritingAnImageAgainInItsLayoutGetsABarrierWithoutTransition) {
  HazardTracker t;
  ImageUse attachment{kColour, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, true, Stage::Graphics};
  EXPECT_TRUE(add(t, {}, {attachment}));
  std::optional<Barrier> b = add(t, {}, {attachment});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->src_stages, kGraphicsStages);
  EXPECT_TRUE(b->src_access & VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
  EXPECT_TRUE(b->transitions.empty());
}

TEST(Hazards, DrawThenCopyOutTransitionsEachWay) {
  // A render loop's shape: draw into the resolve image, copy it out, draw again.
  HazardTracker t;
  ImageUse draw_colour{kColour, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, true, Stage::Graphics};
  ImageUse draw_resolve{kResolve, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, true, Stage::Graphics};
  ImageUse copy_out{kResolve, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, false, Stage::Transfer};
  std::optional<Barrier> b =
      add(t, {read(kA, 0, 64, Stage::Graphics)}, {draw_colour, draw_resolve});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->transitions.size(), 2u);

  b = add(t, {write(kB, 0, 64, Stage::Transfer)}, {copy_out});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->src_stages, kGraphicsStages);
  ASSERT_EQ(b->transitions.size(), 1u);
  EXPECT_EQ(b->transitions[0].image, kResolve);
  EXPECT_EQ(b->transitions[0].from, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(b->transitions[0].to, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);

  b = add(t, {read(kA, 0, 64, Stage::Graphics)}, {draw_colour, draw_resolve});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->src_stages, VkPipelineStageFlags(VK_PIPELINE_STAGE_TRANSFER_BIT));
  ASSERT_EQ(b->transitions.size(), 1u);  // the colour image stayed an attachment
  EXPECT_EQ(b->transitions[0].image, kResolve);
  EXPECT_EQ(b->transitions[0].from, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  EXPECT_EQ(t.barrier_count(), 3u);
}

}  // namespace
}  // namespace vkg
