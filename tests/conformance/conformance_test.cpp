// Every registered conformance case as its own GoogleTest case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "conformance/conformance.h"
#include "conformance/placed.h"
#include "runtime/pipeline.h"
#include "runtime/spirv.h"
#include "tests/common/test_device.h"

namespace vkg::conformance {
namespace {

class Conformance : public ::testing::TestWithParam<Case> {};

TEST_P(Conformance, GpuMatchesReference) {
  const Case& c = GetParam();
  Result r = c.run(testing_support::device(), c.tolerance);
  EXPECT_GT(r.elements, 0u);
  EXPECT_EQ(r.failures, 0u) << c.kernel << " " << c.name << ": " << r.failures << " of "
                            << r.elements << " elements outside " << c.tolerance.str() << "; "
                            << r.first_failure;
}

TEST(Guards, AWriteIntoAGuardIsReportedAndAnIntactOneIsNot) {
  Device& device = testing_support::device();
  take_guard_damage();
  std::vector<float> values = {1, 2, 3, 4};
  {
    Placed untouched(device, values, {4});
    Placed hit(device, values, {4}, 3, 5);
    Recording rec(device);
    rec.fill(*hit.tensor().buffer, 0, (3 + 4) * 4, 4);  // the first float after the tensor
    rec.submit();
  }
  std::vector<std::string> damage = take_guard_damage();
  ASSERT_EQ(damage.size(), 1u);
  EXPECT_NE(damage[0].find("guard float 7 of a 4 tensor"), std::string::npos) << damage[0];
  EXPECT_TRUE(take_guard_damage().empty());
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string name = info.param.kernel + "_" + info.param.name + "_" + std::to_string(info.index);
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

// ctest runs the suite as two processes side by side, since a CPU driver compiles each
// pipeline on the thread that asks for it: VKG_CONFORMANCE_PART=gemm takes the GEMM families
// (all but the storage-buffer one), =rest every other case; unset, the whole suite.
const char* part() {
  return std::getenv("VKG_CONFORMANCE_PART");
}

std::vector<Case> cases_of_this_part() {
  std::vector<Case> cases = all_cases();
  if (!part()) return cases;
  const std::string which = part();
  if (which != "gemm" && which != "rest")
    throw std::invalid_argument("VKG_CONFORMANCE_PART must be gemm or rest, not '" + which + "'");
  auto in_gemm_part = [](const Case& c) {
    return c.kernel.rfind("gemm", 0) == 0 && c.kernel != "gemm_ssbo";
  };
  std::erase_if(cases, [&](const Case& c) { return in_gemm_part(c) != (which == "gemm"); });
  return cases;
}

INSTANTIATE_TEST_SUITE_P(All, Conformance, ::testing::ValuesIn(cases_of_this_part()), case_name);

// After a full run, every embedded compute shader must have been built by some case: a
// kernel no case reaches is a kernel nobody checks. Some are reached only through an op's
// variants, e.g. col2im (transposed convolutions and backward-data passes whose input is
// narrower than the kernel), conv_weight_grad and conv_bias_grad (every *_backward_weight),
// interp_backward, repeat_backward, and gemm_ssbo (the forced storage-buffer plan). The "rest"
// part builds every shader too (gemm.comp through the transposed convs' GEMM + col2im path).
void check_every_shader_ran(Device& device) {
  // A partial run proves nothing.
  if (::testing::GTEST_FLAG(filter) != "*" || (part() && std::string(part()) == "gemm")) return;
  auto built = device.pipelines().shaders();
  for (const EmbeddedShader& shader : embedded_shaders()) {
    std::string name = shader.name;
    if (name.size() < 5 || name.substr(name.size() - 5) != ".comp") continue;
    EXPECT_TRUE(built.count(name)) << name << " is embedded but no conformance case runs it";
  }
}

const bool registered = (testing_support::at_teardown(check_every_shader_ran), true);

}  // namespace
}  // namespace vkg::conformance
