#include "nn/tensor.h"

#include <gtest/gtest.h>

#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using testing_support::device;

TEST(Tensor, AShapeWhoseProductWrapsIsRejected) {
  Buffer b(device(), 64);
  // 65536 x 65536 is 2^32 elements: 0 in 32-bit arithmetic, once accepted with numel() 0.
  EXPECT_THROW(Tensor(b, {65536, 65536}), std::out_of_range);
  // 2^64 elements: 0 even in 64-bit arithmetic.
  EXPECT_THROW(Tensor(b, {65536, 65536, 65536, 65536}), std::out_of_range);
  EXPECT_THROW(Tensor(b, {17}), std::out_of_range);  // one float past 64 bytes
  EXPECT_EQ(Tensor(b, {4, 4}).numel(), 16u);
  EXPECT_EQ(Tensor(b, {2, 8}, 0).range().size, 64u);
}

TEST(Tensor, AnOffsetPastTheBufferIsRejected) {
  Buffer b(device(), 64);
  EXPECT_THROW(Tensor(b, {1}, 16), std::out_of_range);
  EXPECT_THROW(Tensor(b, {1}, UINT32_MAX), std::out_of_range);  // offset + 1 wraps in 32 bits
  EXPECT_THROW(Tensor(b, {2}, 15), std::out_of_range);
  Tensor last(b, {1}, 15);
  EXPECT_EQ(last.range().offset, 60u);
}

TEST(Tensor, AZeroDimensionMakesAnEmptyViewWhateverTheOthers) {
  Buffer b(device(), 64);
  EXPECT_EQ(Tensor(b, {0, 65536, 65536}).numel(), 0u);
  EXPECT_EQ(Tensor(b, {3, 0}, 16).numel(), 0u);  // empty at the end of the buffer
}

TEST(Tensor, AViewToAnotherCountIsRejected) {
  Buffer b(device(), 64);
  Tensor t(b, {16});
  EXPECT_EQ(t.view({4, 4}).shape, (std::vector<uint32_t>{4, 4}));
  EXPECT_THROW(t.view({65536, 65536, 16}), std::invalid_argument);  // wraps to 16 in 32 bits
}

}  // namespace
}  // namespace vkg::nn
