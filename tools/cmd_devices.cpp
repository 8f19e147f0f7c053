// vkgesture devices: every Vulkan device, the limits that matter here, and which is chosen.
#include <cstdio>
#include <string>

#include "runtime/device.h"
#include "runtime/host_cpu.h"
#include "runtime/tile_profile.h"
#include "tools/commands.h"

namespace vkg::cli {

void add_devices(CLI::App& app) {
  auto* cmd = app.add_subcommand("devices", "List Vulkan devices and mark the one vkgesture uses");
  cmd->callback([] {
    Instance instance;
    auto devices = list_devices(instance);
    uint32_t chosen = choose_device(devices);
    for (const DeviceInfo& d : devices) {
      std::printf("%s %u: %s (%s)\n", d.index == chosen ? "*" : " ", d.index, d.name.c_str(),
                  d.type_name().c_str());
      std::printf("    Vulkan %s, driver %s, subgroup %u, shared memory %u KiB\n",
                  d.api_version_string().c_str(), d.driver_version_string().c_str(),
                  d.subgroup_size, d.max_shared_memory / 1024);
      std::printf("    max workgroup %u x %u x %u (%u invocations), storage buffer range %u MiB\n",
                  d.max_workgroup_size[0], d.max_workgroup_size[1], d.max_workgroup_size[2],
                  d.max_workgroup_invocations, d.max_storage_buffer_range >> 20);
      std::printf(
          "    texel buffer %u elements, push constants %u B, unified memory %s, timestamps %s\n",
          d.max_texel_buffer_elements, d.max_push_constants, d.unified_memory ? "yes" : "no",
          d.timestamps ? "yes" : "no");
      std::printf("    tile profile %s\n", d.tiles->name);
      if (d.type == VK_PHYSICAL_DEVICE_TYPE_CPU)
        std::printf("    host CPU %s\n", describe_host_cpu().c_str());
    }
    std::printf("chosen: %u %s (set VKG_DEVICE=<index|name> to override)\n", chosen,
                devices[chosen].name.c_str());
    std::string names;
    for (const TileProfile& p : tile_profiles())
      names += (names.empty() ? "" : " ") + std::string(p.name);
    std::printf("tile profiles (VKG_TILE_PROFILE=<name> forces one): %s\n", names.c_str());
  });
}

}  // namespace vkg::cli
