#pragma once
// Faults injected for tests of what a command does when the GPU fails, set by the environment:
//   VKG_FAULT=device-lost@N   the Nth queue submission fails with VK_ERROR_DEVICE_LOST
//   VKG_FAULT=alloc@N         the Nth buffer or image memory allocation fails with
//                             VK_ERROR_OUT_OF_DEVICE_MEMORY
// (both may be given, comma-separated; N counts from 1 over the process, each fault fires
// once). Unset, a check is a branch.
#include <vulkan/vulkan.h>

namespace vkg {

enum class Fault { Submit, Allocation };

// VK_SUCCESS, or the result the call of `kind` is to fail with this time. Throws
// std::runtime_error naming VKG_FAULT when it cannot be read.
VkResult injected_fault(Fault kind);

}  // namespace vkg
