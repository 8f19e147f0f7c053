#include "runtime/buffer.h"

#include <gtest/gtest.h>

#include <numeric>

#include "runtime/allocator.h"
#include "tests/common/test_device.h"

namespace vkg {
namespace {

using testing_support::device;

TEST(Buffer, UploadDownloadRoundTrip) {
  std::vector<float> values(1000);
  std::iota(values.begin(), values.end(), -3.0f);
  Buffer b = Buffer::of<float>(device(), values);
  EXPECT_EQ(b.download<float>(), values);
  std::vector<float> part = {7, 8, 9};
  b.upload<float>(part, 4 * 10);
  EXPECT_EQ(b.download<float>()[11], 8.0f);
}

TEST(Buffer, HostBuffersAreMapped) {
  Buffer b(device(), 64, MemoryUse::Host);
  EXPECT_TRUE(b.mapped());
  static_cast<float*>(b.data())[3] = 4.5f;
  EXPECT_EQ(b.download<float>()[3], 4.5f);
}

TEST(Buffer, OutOfRangeTransfersThrow) {
  Buffer b(device(), 64);
  std::vector<float> big(17);
  EXPECT_THROW(b.upload<float>(big), std::out_of_range);
  float one;
  EXPECT_THROW(b.download(&one, 4, 64), std::out_of_range);
}

TEST(Allocator, SmallBuffersShareBlocksAndMemoryIsReused) {
  Allocator& allocator = device().allocator();
  size_t blocks_before = allocator.block_count();
  VkDeviceSize in_use_before = allocator.bytes_in_use();
  {
    std::vector<Buffer> buffers;
    for (int i = 0; i < 100; ++i) buffers.emplace_back(device(), 4096 + i * 16);
    EXPECT_LE(allocator.block_count(), blocks_before + 1);
    EXPECT_GE(allocator.bytes_in_use(), in_use_before + 100 * 4096);
  }
  EXPECT_EQ(allocator.bytes_in_use(), in_use_before);
  Buffer again(device(), 4096);
  EXPECT_LE(allocator.block_count(), blocks_before + 1);
}

TEST(Allocator, LargeBuffersGetTheirOwnBlockAndReturnIt) {
  Allocator& allocator = device().allocator();
  size_t before = allocator.block_count();
  {
    Buffer big(device(), Allocator::kBlockSize);
    EXPECT_EQ(allocator.block_count(), before + 1);
  }
  EXPECT_EQ(allocator.block_count(), before);
}

TEST(Buffer, ABufferLargerThanTheDeviceAllowsIsAClearError) {
  try {
    Buffer huge(device(), VkDeviceSize(1) << 50);
    FAIL() << "a 1 PiB buffer was created";
  } catch (const std::runtime_error& e) {
    std::string message = e.what();
    EXPECT_NE(message.find("exceeds"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace vkg
