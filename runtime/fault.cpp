#include "runtime/fault.h"

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace vkg {
namespace {

struct Plan {
  long long at[2] = {0, 0};  // per Fault: the call that fails, 0 for none
};

Plan read_plan() {
  Plan plan;
  const char* value = std::getenv("VKG_FAULT");
  if (!value || !*value) return plan;
  const std::string text = value;
  for (size_t begin = 0; begin <= text.size();) {
    const size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    const size_t at = item.find('@');
    const std::string kind = item.substr(0, at);
    char* rest = nullptr;
    const long long n =
        at == std::string::npos ? 0 : std::strtoll(item.c_str() + at + 1, &rest, 10);
    const int index = kind == "device-lost" ? 0 : kind == "alloc" ? 1 : -1;
    if (index < 0 || n < 1 || *rest != '\0')
      throw std::runtime_error("VKG_FAULT=" + text +
                               ": expected device-lost@N or alloc@N (N >= 1), comma-separated");
    plan.at[index] = n;
    begin = end + 1;
  }
  return plan;
}

}  // namespace

VkResult injected_fault(Fault kind) {
  static const Plan plan = read_plan();
  static std::atomic<long long> calls[2];
  const int index = kind == Fault::Submit ? 0 : 1;
  if (plan.at[index] == 0) return VK_SUCCESS;
  if (++calls[index] != plan.at[index]) return VK_SUCCESS;
  return kind == Fault::Submit ? VK_ERROR_DEVICE_LOST : VK_ERROR_OUT_OF_DEVICE_MEMORY;
}

}  // namespace vkg
