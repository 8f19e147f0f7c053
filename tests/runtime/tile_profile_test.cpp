// The tile profile a device gets: forced by VKG_TILE_PROFILE, the GPU's for GPUs, and for CPU
// devices the one measured at the vector level lavapipe targets on this host, which Mesa's
// GALLIUM_OVERRIDE_CPU_CAPS narrows (ctest runs this binary a second time with it set to
// "avx", the way to measure an AVX2 machine's profile on an AVX-512 one).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

#include "runtime/host_cpu.h"
#include "runtime/tile_profile.h"

namespace vkg {
namespace {

// Sets an environment variable for one scope and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value, 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_.empty())
      unsetenv(name_);
    else
      setenv(name_, old_.c_str(), 1);
  }

 private:
  const char* name_;
  std::string old_;
};

bool has_extension(const char* name) {
  for (const std::string& e : host_cpu().vector_extensions)
    if (e == name) return true;
  return false;
}

TEST(TileProfile, NamesAreUniqueAndEveryProfileIsUsable) {
  std::set<std::string> names;
  for (const TileProfile& p : tile_profiles()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    for (uint32_t size : {p.big_m, p.big_n, p.k_unroll, p.small_m, p.small_n, p.small_n_narrow})
      EXPECT_EQ(size % 4, 0u) << p.name << ": the tile kernels need multiples of 4";
    for (uint32_t size : {p.gathered_m, p.small_window_m, p.small_transposed_m})
      EXPECT_EQ(size % 4, 0u) << p.name << ": 0 or a multiple of 4";
    EXPECT_GT(p.small_window_local_y, 0u) << p.name;
  }
  EXPECT_TRUE(names.count("gpu") && names.count("lavapipe-avx512") && names.count("lavapipe-avx2"));
}

TEST(TileProfile, GpusGetTheGpuProfileAndCpusTheirVectorLevels) {
  ScopedEnv unforced("VKG_TILE_PROFILE", nullptr);
  EXPECT_STREQ(choose_tile_profile(VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU).name, "gpu");
  EXPECT_FALSE(choose_tile_profile(VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU).cpu);
  const char* expected =
      host_cpu().driver_isa == VectorIsa::Avx512 ? "lavapipe-avx512" : "lavapipe-avx2";
  EXPECT_STREQ(choose_tile_profile(VK_PHYSICAL_DEVICE_TYPE_CPU).name, expected);
}

TEST(TileProfile, TheEnvironmentForcesOneAndAnUnknownNameIsListed) {
  {
    ScopedEnv forced("VKG_TILE_PROFILE", "untall");
    EXPECT_STREQ(choose_tile_profile(VK_PHYSICAL_DEVICE_TYPE_CPU).name, "untall");
    EXPECT_STREQ(choose_tile_profile(VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU).name, "untall");
  }
  ScopedEnv bogus("VKG_TILE_PROFILE", "bogus");
  try {
    choose_tile_profile(VK_PHYSICAL_DEVICE_TYPE_CPU);
    FAIL() << "an unknown profile was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("VKG_TILE_PROFILE=bogus"));
    EXPECT_THAT(e.what(), testing::HasSubstr("lavapipe-avx2"));
  }
}

TEST(HostCpu, TheDriversLevelIsTheCpusCappedByTheOverride) {
  const HostCpu& cpu = host_cpu();
  EXPECT_FALSE(cpu.model.empty());
#if defined(__x86_64__)
  // Every x86-64 CPU that runs Debian 12's lavapipe at speed has SSE4.1; AVX2 and AVX-512F
  // set their levels.
  EXPECT_EQ(cpu.cpu_isa == VectorIsa::Avx512, has_extension("AVX-512F"));
  EXPECT_EQ(cpu.cpu_isa >= VectorIsa::Avx2, has_extension("AVX2"));
#endif
  const char* override_caps = std::getenv("GALLIUM_OVERRIDE_CPU_CAPS");
  if (override_caps && !std::strcmp(override_caps, "avx")) {
    EXPECT_EQ(cpu.driver_isa, std::min(cpu.cpu_isa, VectorIsa::Avx2));
  } else if (!override_caps) {
    EXPECT_EQ(cpu.driver_isa, cpu.cpu_isa);
  }
  EXPECT_THAT(describe_host_cpu(),
              testing::HasSubstr(std::string("lavapipe targets ") + isa_name(cpu.driver_isa)));
}

TEST(HostCpu, TheSettingsNameWhatIsSet) {
  ScopedEnv threads("LP_NUM_THREADS", "3");
  ScopedEnv width("LP_NATIVE_VECTOR_WIDTH", nullptr);
  EXPECT_THAT(lavapipe_settings(), testing::HasSubstr("LP_NUM_THREADS=3"));
  EXPECT_THAT(lavapipe_settings(), testing::Not(testing::HasSubstr("LP_NATIVE_VECTOR_WIDTH")));
}

}  // namespace
}  // namespace vkg
