// The register tile plan_gemm_tile gives a CPU driver for outputs of each size: 4 x 4 blocks
// where the whole dispatch is tiny work (few outputs, or few multiply-adds in all), the
// profile's small blocks for one inference window's layers, and its big blocks for a training
// batch. Plans never change results (conformance runs every plan against the CPU
// references); these tests pin which one the planner picks.
#include <gtest/gtest.h>

#include "runtime/device.h"
#include "runtime/gemm.h"
#include "runtime/tile_profile.h"
#include "tests/common/test_device.h"

namespace vkg {
namespace {

using testing_support::device;

class GemmPlan : public testing::Test {
 protected:
  void SetUp() override {
    if (!profile().cpu) GTEST_SKIP() << "a GPU's profile plans 4 x 4 blocks for every output";
  }
  static const TileProfile& profile() { return *device().info().tiles; }
};

TEST_F(GemmPlan, FewMultiplyAddsTakeFourByFourBlocks) {
  // A width-16 decoder's 3-tap Conv1d at batch 2: 16 x 256 outputs over 48 products each,
  // 196 608 multiply-adds.
  GemmTile decoder = plan_gemm_tile(device(), 16, 256, 1, 48, true);
  EXPECT_EQ(decoder.tile_m, 4u);
  EXPECT_EQ(decoder.tile_n, 4u);
  // The same outputs over 768 products (a width-256 decoder's channels): the small block.
  GemmTile wide = plan_gemm_tile(device(), 16, 256, 1, 768, true);
  EXPECT_EQ(wide.tile_m, profile().small_m);
  EXPECT_GT(wide.tile_n, 4u);
  // Just under and at 2^20 multiply-adds.
  EXPECT_EQ(plan_gemm_tile(device(), 64, 64, 1, 255, false).tile_m, 4u);
  EXPECT_EQ(plan_gemm_tile(device(), 64, 64, 1, 256, false).tile_m, profile().small_m);
}

TEST_F(GemmPlan, BigOutputsTakeBigBlocksUnlessTheirWorkIsTiny) {
  GemmTile batch = plan_gemm_tile(device(), 256, 1024, 1, 768, false);
  EXPECT_EQ(batch.tile_m, profile().big_m);
  EXPECT_EQ(batch.tile_n, profile().big_n);
  // 256 x 1024 outputs of 2 products each: half a million multiply-adds.
  GemmTile shallow = plan_gemm_tile(device(), 256, 1024, 1, 2, false);
  EXPECT_EQ(shallow.tile_m, 4u);
  EXPECT_EQ(shallow.tile_n, 4u);
}

TEST_F(GemmPlan, FewOutputsTakeFourByFourBlocksAtAnyDepth) {
  GemmTile deep = plan_gemm_tile(device(), 8, 8, 1, 1 << 20, false);
  EXPECT_EQ(deep.tile_m, 4u);
  EXPECT_EQ(deep.tile_n, 4u);
}

TEST_F(GemmPlan, SmallOutputsPutTheLanesWhereTheyPadLess) {
  // audio.c2 in an inference window: 128 x 160 outputs. Lanes along the columns would compute
  // two blocks of 8 x 16 = 128 columns (256 for 160); along the rows, 16-column blocks fit.
  GemmTile c2 = plan_gemm_tile(device(), 128, 160, 1, 512, true);
  EXPECT_TRUE(c2.rows_along_x);
  EXPECT_EQ(c2.tile_n, profile().small_n_narrow);
  EXPECT_EQ(c2.tile_n * c2.local_y * 10, 160u) << "ten blocks of columns, none padded";
  // A decoder's 256 x 128 fills its lanes' columns exactly: they stay along the columns.
  GemmTile decoder = plan_gemm_tile(device(), 256, 128, 1, 768, true);
  EXPECT_FALSE(decoder.rows_along_x);
  EXPECT_EQ(decoder.tile_n, profile().small_n);
}

}  // namespace
}  // namespace vkg
