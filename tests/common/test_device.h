#pragma once
// One Vulkan device per test binary; at exit the run fails if validation reported errors.
#include <functional>

#include "runtime/device.h"

namespace vkg::testing_support {

Device& device();

// Runs `check` after the last test, before the shared device is destroyed.
void at_teardown(std::function<void(Device&)> check);

}  // namespace vkg::testing_support
