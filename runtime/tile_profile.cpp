#include "runtime/tile_profile.h"

#include <array>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace vkg {
namespace {

TileProfile gpu_profile() {
  TileProfile p;
  p.name = "gpu";
  p.big_m = p.big_n = p.small_m = p.small_n = p.small_n_narrow = 4;
  p.gathered_m = 0;
  p.winograd_columns = 0;
  p.cpu = false;
  return p;
}

// Each level's profile won among the candidates below in tools/measure-tile-profiles.sh, run on
// an AVX-512 EPYC as it is and narrowed to AVX2 (docs/benchmarks.md#tile-profiles). No candidate
// beat TileProfile's defaults for training beyond the run-to-run spread on either level. The
// inference window's layers, each timed under a dozen blocks (docs/benchmarks.md, "Row windows
// by level"), part them: the decoders' Conv1d run fastest in 8 x 16 blocks at AVX-512 and in
// 4 x 16 ones at AVX2 (16 rows a workgroup either way), and the U-Net's transposed convs in
// 32-row blocks at AVX-512, where at AVX2 no block beat the planned one.
TileProfile lavapipe_avx512() {
  TileProfile p;
  p.name = "lavapipe-avx512";
  p.small_window_m = 8;
  p.small_window_local_y = 2;
  p.small_transposed_m = 32;
  return p;
}

TileProfile lavapipe_avx2() {
  TileProfile p;
  p.name = "lavapipe-avx2";
  p.small_window_m = 4;
  p.small_window_local_y = 4;
  return p;
}

// The candidates each measured default was chosen among: one knob changed from the AVX-512
// profile each.
TileProfile candidate(const char* name, void (*change)(TileProfile&)) {
  TileProfile p = lavapipe_avx512();
  p.name = name;
  change(p);
  return p;
}

const std::array<TileProfile, 9>& all_profiles() {
  static const std::array<TileProfile, 9> profiles = {
      gpu_profile(),
      lavapipe_avx512(),
      lavapipe_avx2(),
      candidate("big-16x8", [](TileProfile& p) { p.big_n = 8; }),
      candidate("big-8x16", [](TileProfile& p) { p.big_m = 8; }),
      candidate("untall", [](TileProfile& p) { p.gathered_m = 0; }),
      candidate("k-unroll-4", [](TileProfile& p) { p.k_unroll = 4; }),
      candidate("small-8", [](TileProfile& p) { p.small_m = 8; }),
      candidate("winograd-128", [](TileProfile& p) { p.winograd_columns = 128; }),
  };
  return profiles;
}

const TileProfile& named(const char* name) {
  for (const TileProfile& p : all_profiles())
    if (!std::strcmp(p.name, name)) return p;
  std::string names;
  for (const TileProfile& p : all_profiles()) {
    if (!names.empty()) names += ", ";
    names += p.name;
  }
  throw std::invalid_argument("VKG_TILE_PROFILE=" + std::string(name) +
                              " names no tile profile; the profiles are " + names);
}

}  // namespace

std::span<const TileProfile> tile_profiles() {
  return all_profiles();
}

const TileProfile& choose_tile_profile(VkPhysicalDeviceType type) {
  if (const char* forced = std::getenv("VKG_TILE_PROFILE"); forced && *forced) return named(forced);
  if (type != VK_PHYSICAL_DEVICE_TYPE_CPU) return named("gpu");
  return named(host_cpu().driver_isa >= VectorIsa::Avx512 ? "lavapipe-avx512" : "lavapipe-avx2");
}

}  // namespace vkg
