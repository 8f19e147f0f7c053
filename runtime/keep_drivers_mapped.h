#pragma once

namespace vkg {

// In builds with AddressSanitizer: marks every shared object loaded so far (after
// vkCreateInstance: the Vulkan driver, its LLVM, any layer) as never to be unloaded. The
// loader unloads drivers and layers when the last instance is destroyed, before LeakSanitizer
// looks at the heap at exit; allocations a driver keeps for the life of the process would then
// be reported from "<unknown module>", with no library name for tools/lsan.supp to match.
// Kept mapped, they are reported under their library and suppressed by name. Does nothing in
// other builds.
void keep_drivers_mapped();

}  // namespace vkg
