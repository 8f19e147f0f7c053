// The register tiles one inference window's convolutions record with on a CPU driver: the
// planner's small blocks, changed where the profile says so for the kernels that read rows
// through windows (the decoders' Conv1d, the U-Net's ConvTranspose1d). ctest also runs these
// under each lavapipe profile forced (VKG_TILE_PROFILE), so both branches run on any host.
// Tiles never change results (conformance runs every plan against the CPU references).
#include <gtest/gtest.h>

#include "conformance/placed.h"
#include "nn/ops/conv.h"
#include "runtime/device.h"
#include "runtime/tile_profile.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::Placed;
using testing_support::device;
using Shape = std::vector<uint32_t>;

// Zeros 4 floats into their buffer: aligned, as the activations' arena places every tensor, so
// that the kernels can read x's rows through windows.
Placed zeros(const Shape& shape) {
  size_t n = 1;
  for (uint32_t d : shape) n *= d;
  return Placed(device(), std::vector<float>(n), shape, 4);
}

class ConvPlan : public testing::Test {
 protected:
  void SetUp() override {
    if (!profile().cpu) GTEST_SKIP() << "a GPU's profile plans 4 x 4 blocks for every output";
  }
  static const TileProfile& profile() { return *device().info().tiles; }

  static GemmTile decoder_layer(uint32_t batch, uint32_t in, uint32_t out) {
    Conv1dParams same;
    same.pad_left = same.pad_right = 1;
    Placed x = zeros({batch, in, 128}), w = zeros({out, in, 3}), y = zeros({batch, out, 128});
    return conv1d_tile(device(), x.tensor(), w.tensor(), y.tensor(), same);
  }
  // A U-Net up layer: in -> 256 channels, kernel 4, stride 2, padding 1, `frames` -> 2 x.
  static GemmTile up_layer(uint32_t in, uint32_t frames) {
    ConvTranspose1dParams doubling;
    doubling.stride = 2;
    doubling.padding = 1;
    Placed x = zeros({1, in, frames}), w = zeros({in, 256, 4}), y = zeros({1, 256, 2 * frames});
    return conv_transpose1d_tile(device(), x.tensor(), w.tensor(), y.tensor(), doubling);
  }
};

TEST_F(ConvPlan, DecoderLayersOfAWindowTakeTheProfilesWindowRows) {
  const bool windowed = profile().small_window_m != 0;
  for (uint32_t in : {288u, 256u}) {  // c1 reads audio and pose features, c2 the hidden layer
    GemmTile t = decoder_layer(1, in, 256);
    EXPECT_EQ(t.tile_m, windowed ? profile().small_window_m : profile().small_m) << in;
    EXPECT_EQ(t.local_y, windowed ? profile().small_window_local_y : 2u) << in;
    EXPECT_EQ(t.tile_n, profile().small_n) << in;
    EXPECT_FALSE(t.rows_along_x) << in;
  }
  // A training batch of the same layer is a big output: the profile's big or tall block.
  EXPECT_GE(decoder_layer(16, 288, 256).tile_m, profile().big_m);
}

TEST_F(ConvPlan, UpLayersOfAWindowTakeTheProfilesTransposedRows) {
  // up.3 (512 -> 256 channels, 64 -> 128 frames), up.2 (32 -> 64) and up.1 (16 -> 32): 256
  // rows, 64, 32 and 16 columns a phase.
  for (uint32_t frames : {64u, 32u, 16u}) {
    SCOPED_TRACE(std::to_string(frames) + " frames in");
    GemmTile t = up_layer(512, frames);
    EXPECT_TRUE(t.rows_along_x);
    if (profile().small_transposed_m) {
      EXPECT_EQ(t.tile_m, profile().small_transposed_m);
      EXPECT_EQ(t.tile_n, profile().small_n);
      EXPECT_EQ(t.local_y, 1u);
    } else {
      EXPECT_EQ(t.tile_m, profile().small_m);
    }
  }
  // up.0 (8 frames in): tiny work, 4 x 4 blocks on any profile.
  EXPECT_EQ(up_layer(256, 8).tile_m, 4u);
  // The taller block is the strided layers' (where it was measured): a stride-1 transposed conv
  // of the same size (a 3-tap Conv1d's input gradient) keeps the planned one.
  ConvTranspose1dParams unit;
  unit.padding = 1;
  Placed x = zeros({1, 256, 32}), w = zeros({256, 256, 3}), y = zeros({1, 256, 32});
  EXPECT_EQ(conv_transpose1d_tile(device(), x.tensor(), w.tensor(), y.tensor(), unit).tile_m,
            profile().small_m);
}

}  // namespace
}  // namespace vkg::nn
