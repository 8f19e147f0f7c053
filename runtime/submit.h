#pragma once
// One-off command buffers (staging copies): record, submit, wait with a timeout.
#include <vulkan/vulkan.h>

#include <chrono>
#include <functional>

namespace vkg {

class Device;

// How long a submission may run before it is reported as a hang (VKG_GPU_TIMEOUT seconds,
// default 600).
std::chrono::nanoseconds gpu_timeout();

// Submits `cmd` with a fresh fence and waits; throws on a hang or device loss.
void submit_and_wait(Device& device, VkCommandBuffer cmd, const char* what);

// Records a command buffer that first waits for all earlier GPU work, submits it and waits.
void submit_once(Device& device, const std::function<void(VkCommandBuffer)>& record);

}  // namespace vkg
