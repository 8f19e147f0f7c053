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
  PipelineDesc a{"sgd.comp",
                 {Binding::ReadWrite, Binding::TexelFloat, Binding::ReadWrite, Binding::Read},
                 {0},
                 24};
  PipelineDesc b = a;
  b.constants = {1};
  const Pipeline& pa = cache.get(a);
  EXPECT_EQ(&pa, &cache.get(a));
  EXPECT_NE(&pa, &cache.get(b));
}

TEST(Spirv, BindingsAreReflectedWithTheirQualifiers) {
  // sgd.comp: read-write param, the gradient through a samplerBuffer, read-write momentum,
  // a readonly step block.
  std::vector<ShaderBinding> b = reflect_bindings(find_shader("sgd.comp"));
  ASSERT_EQ(b.size(), 4u);
  for (uint32_t i = 0; i < 4; ++i) {
    EXPECT_EQ(b[i].binding, i);
    EXPECT_EQ(b[i].storage_buffer, i != 1) << i;
    EXPECT_EQ(b[i].texel_buffer, i == 1) << i;
  }
  for (uint32_t i : {0u, 2u, 3u}) EXPECT_FALSE(b[i].non_readable) << i;
  EXPECT_FALSE(b[0].non_writable);
  EXPECT_FALSE(b[2].non_writable);
  EXPECT_TRUE(b[3].non_writable);
  // eltwise_backward.comp reads x and dy through samplerBuffers and reads and writes dx (a
  // float and a vec4 view of one binding, reflected once).
  std::vector<ShaderBinding> e = reflect_bindings(find_shader("eltwise_backward.comp"));
  ASSERT_EQ(e.size(), 3u);
  EXPECT_TRUE(e[0].texel_buffer);
  EXPECT_TRUE(e[1].texel_buffer);
  EXPECT_TRUE(e[2].storage_buffer);
  EXPECT_FALSE(e[2].non_readable);
  EXPECT_FALSE(e[2].non_writable);
  std::vector<ShaderBinding> fill = reflect_bindings(find_shader("fill.comp"));
  ASSERT_EQ(fill.size(), 1u);
  EXPECT_TRUE(fill[0].non_readable);
  EXPECT_FALSE(fill[0].non_writable);
  // conv.comp reads x, the weight, the bias and its epilogue's four BatchNorm tensors
  // through samplerBuffers and writes y through a storage buffer.
  std::vector<ShaderBinding> conv = reflect_bindings(find_shader("conv.comp"));
  ASSERT_EQ(conv.size(), 8u);
  for (uint32_t i : {0u, 1u, 2u, 4u, 5u, 6u, 7u}) EXPECT_TRUE(conv[i].texel_buffer) << i;
  EXPECT_TRUE(conv[3].storage_buffer);
  std::vector<uint32_t> garbage = {1, 2, 3, 4, 5, 6};
  EXPECT_THROW(reflect_bindings(garbage), std::invalid_argument);
}

TEST(Pipelines, ABindingDeclaredWithTheWrongAccessIsRejected) {
  PipelineCache& cache = testing_support::device().pipelines();
  auto message = [&](const PipelineDesc& desc) -> std::string {
    try {
      cache.get(desc);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  const Binding texel = Binding::TexelFloat, rw = Binding::ReadWrite, read = Binding::Read;
  // param is read and written: declaring it Read would drop the barriers after this dispatch.
  EXPECT_EQ(message({"sgd.comp", {read, texel, rw, read}, {0}, 24}),
            "sgd.comp: binding 0 declared Read but the shader may write it (not readonly)");
  EXPECT_EQ(message({"sgd.comp", {rw, read, rw, read}, {0}, 24}),
            "sgd.comp: binding 1 declared Read but the shader's binding is not a storage buffer");
  EXPECT_EQ(message({"fill.comp", {Binding::ReadWrite}, {}, 12}),
            "fill.comp: binding 0 declared ReadWrite but the shader declares it writeonly");
  EXPECT_EQ(message({"sgd.comp", {Binding::Write, texel, rw, read}, {0}, 24}),
            "sgd.comp: binding 0 declared Write but the shader may read it (not writeonly)");
  EXPECT_EQ(message({"fill.comp", {Binding::TexelFloat}, {}, 12}),
            "fill.comp: binding 0 declared TexelFloat but the shader's binding is not a "
            "samplerBuffer");
  EXPECT_EQ(message({"fill.comp", {Binding::Write, Binding::Read}, {}, 12}),
            "fill.comp: binding 1 declared Read but the shader has no such binding");
  EXPECT_EQ(message({"sgd.comp", {rw, texel, rw}, {0}, 24}),
            "sgd.comp: the shader uses binding 3 but only 3 are declared");
  EXPECT_EQ(message({"fill.comp", {Binding::Write}, {}, 12}), "accepted");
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
