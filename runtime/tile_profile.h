#pragma once
// The register tiles the GEMM-shaped kernels take on a kind of device. On a CPU driver the
// block that wins depends on what its code generator targets, so each kind of CPU lavapipe has
// been measured on gets the profile that won there (docs/benchmarks.md#tile-profiles says how
// to measure a new one); GPUs take small tiles. The planner (runtime/gemm.h) reads the profile
// from DeviceInfo, so `vkgesture devices` shows which one a device got.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>

#include "runtime/host_cpu.h"

namespace vkg {

struct TileProfile {
  const char* name = "";
  // Outputs of at least 256 x 256 values: big_m x big_n blocks, 16 invocations along x.
  uint32_t big_m = 16, big_n = 16;
  uint32_t k_unroll = 8;
  // Gathered operands (implicit-GEMM convolutions) where the output still gives at least four
  // workgroups: blocks this tall, which reuse each gathered value over more rows; 0: big_m.
  uint32_t gathered_m = 32;
  // Smaller outputs: small_m x small_n blocks (small_n_narrow for outputs narrower than
  // small_n columns per lane), one SIMD width along x and two invocations along y. Outputs
  // under 64 x 64 values take 4 x 4 blocks.
  uint32_t small_m = 16, small_n = 16, small_n_narrow = 8;
  // Small outputs of the convolutions that read rows through windows (nn/ops/conv.cpp), where
  // B's loads are cheap: a Conv1d whose columns fill whole blocks along the lanes takes blocks
  // small_window_m rows tall with small_window_local_y invocations along y, and a strided
  // ConvTranspose1d layer whose rows fill them (lanes along the rows) takes small_transposed_m
  // rows with one invocation along y. 0: as planned.
  uint32_t small_window_m = 0, small_window_local_y = 2, small_transposed_m = 0;
  // Conv1d layers of the Winograd geometry take F(4, 3) from this many output columns
  // (batch x time) up; 0: never.
  uint32_t winograd_columns = 256;
  bool cpu = true;  // false: the GPU profile (4 x 4 tiles, 16 x 16 invocations)
};

// Every profile, the measured defaults first, then the candidates `bench` compares them with.
std::span<const TileProfile> tile_profiles();
// The profile a device gets: VKG_TILE_PROFILE=<name> forces one of tile_profiles() (to measure
// them; an unknown name throws, listing the names); else GPUs get "gpu", and CPU devices the
// entry measured for lavapipe at the host's vector level (host_cpu().driver_isa), the AVX2
// entry for a level without one.
const TileProfile& choose_tile_profile(VkPhysicalDeviceType type);

}  // namespace vkg
