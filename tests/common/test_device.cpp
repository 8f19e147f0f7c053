#include "tests/common/test_device.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace vkg::testing_support {
namespace {

std::unique_ptr<Device>& slot() {
  static std::unique_ptr<Device> device;
  return device;
}

std::vector<std::function<void(Device&)>>& checks() {
  static std::vector<std::function<void(Device&)>> list;
  return list;
}

// Checks validation once all tests ran; a validation error anywhere fails the binary.
class ValidationCheck : public ::testing::Environment {
 public:
  void TearDown() override {
    if (slot()) {
      for (auto& check : checks()) check(*slot());
      EXPECT_EQ(slot()->validation_errors(), 0u)
          << "Vulkan validation reported errors (see stderr)";
      slot().reset();
    }
  }
};

const auto* const registered = ::testing::AddGlobalTestEnvironment(new ValidationCheck);

}  // namespace

void at_teardown(std::function<void(Device&)> check) {
  checks().push_back(std::move(check));
}

Device& device() {
  if (!slot()) slot() = std::make_unique<Device>();
  return *slot();
}

}  // namespace vkg::testing_support
