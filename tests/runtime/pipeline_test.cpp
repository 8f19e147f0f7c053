#include "runtime/pipeline.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "runtime/device.h"
#include "runtime/fill.h"
#include "runtime/instance.h"
#include "runtime/spirv.h"
#include "tests/common/test_device.h"

namespace vkg {
namespace {

TEST(Spirv, EveryShaderIsEmbeddedAndValid) {
  auto shaders = embedded_shaders();
  ASSERT_FALSE(shaders.empty());
  for (const EmbeddedShader& s : shaders) {
    ASSERT_GE(s.words.size(), 5u) << s.name;
    EXPECT_EQ(s.words[0], 0x07230203u) << s.name << " lacks the SPIR-V magic number";
  }
  EXPECT_NO_THROW(find_shader("gemm.comp"));
  EXPECT_THROW(find_shader("no_such_kernel.comp"), std::runtime_error);
}

TEST(Pipelines, KeyedByShaderAndConstants) {
  PipelineCache& cache = testing_support::device().pipelines();
  PipelineDesc a{
      "eltwise_backward.comp", {Binding::Read, Binding::Read, Binding::ReadWrite}, {0}, 20};
  PipelineDesc b = a;
  b.constants = {1};
  const Pipeline& pa = cache.get(a);
  EXPECT_EQ(&pa, &cache.get(a));
  EXPECT_NE(&pa, &cache.get(b));
}

// Each Device here reads and writes the pipeline cache in a private folder.
class CacheFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() / ("vkg_cache_" + std::to_string(::getpid()));
    std::filesystem::remove_all(folder_);
    const char* old = std::getenv("XDG_CACHE_HOME");
    saved_ = old ? old : "";
    had_ = old != nullptr;
    setenv("XDG_CACHE_HOME", folder_.c_str(), 1);
  }
  void TearDown() override {
    if (had_)
      setenv("XDG_CACHE_HOME", saved_.c_str(), 1);
    else
      unsetenv("XDG_CACHE_HOME");
    std::filesystem::remove_all(folder_);
  }
  static void use_a_pipeline(Device& d) {
    Buffer x(d, 64);
    Recording rec(d);
    record_fill(rec, x, 1.0f, 0, 16);
    rec.submit();
    EXPECT_EQ(x.download<float>()[15], 1.0f);
  }
  std::filesystem::path folder_;
  std::string saved_;
  bool had_ = false;
};

TEST_F(CacheFolder, CacheIsWrittenAndACorruptOneIsIgnored) {
  {
    Device d;
    use_a_pipeline(d);
  }
  std::vector<std::filesystem::path> files;
  for (auto& e : std::filesystem::directory_iterator(folder_ / "vkgesture"))
    if (e.path().filename().string().rfind("pipelines-", 0) == 0) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u) << "expected one pipeline cache file under " << folder_;
  {
    std::ofstream corrupt(files[0], std::ios::trunc | std::ios::binary);
    corrupt << "this is not a pipeline cache";
  }
  Device d;
  use_a_pipeline(d);
}

TEST(Device, ValidationIsOnWhenAskedAndInstalled) {
  const char* flag = std::getenv("VKG_VALIDATION");
  std::string value = flag ? flag : "";
  bool asked = !value.empty() && value != "0";
  bool installed =
      std::filesystem::exists("/usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json");
  const Instance& instance = testing_support::device().instance();
  EXPECT_EQ(instance.validation_enabled(), asked && installed);
  // "1" and "sync" add synchronization validation; "core" leaves it off.
  EXPECT_EQ(instance.sync_validation_enabled(), asked && installed && value != "core");
}

}  // namespace
}  // namespace vkg
