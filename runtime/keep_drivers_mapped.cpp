#include "runtime/keep_drivers_mapped.h"

#if defined(__SANITIZE_ADDRESS__)
#define VKG_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VKG_ASAN 1
#endif
#endif

#ifdef VKG_ASAN
#include <dlfcn.h>
#include <link.h>

#include <string>
#include <vector>
#endif

namespace vkg {

void keep_drivers_mapped() {
#ifdef VKG_ASAN
  std::vector<std::string> loaded;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* names) {
        if (info->dlpi_name && *info->dlpi_name)
          static_cast<std::vector<std::string>*>(names)->emplace_back(info->dlpi_name);
        return 0;
      },
      &loaded);
  // RTLD_NOLOAD loads nothing new; with RTLD_NODELETE it only changes how an object that is
  // already mapped is treated by dlclose. The handle is deliberately kept open.
  for (const auto& name : loaded) dlopen(name.c_str(), RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}

}  // namespace vkg
