// Every registered conformance case as its own GoogleTest case.
#include <gtest/gtest.h>

#include <cctype>

#include "tests/common/test_device.h"
#include "tests/conformance/conformance.h"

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

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string name = info.param.kernel + "_" + info.param.name + "_" + std::to_string(info.index);
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(All, Conformance, ::testing::ValuesIn(all_cases()), case_name);

}  // namespace
}  // namespace vkg::conformance
