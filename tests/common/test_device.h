#pragma once
// One Vulkan device per test binary; at exit the run fails if validation reported errors.
#include "runtime/device.h"

namespace vkg::testing_support {

Device& device();

}  // namespace vkg::testing_support
