// vkgesture conformance: every kernel's GPU-vs-CPU shape sweep on the chosen device, as a
// table; exits non-zero when any case fails. For testing a driver or a new GPU.
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "conformance/conformance.h"
#include "tools/commands.h"

namespace vkg::cli {

void add_conformance(CLI::App& app) {
  auto* cmd = app.add_subcommand("conformance", "Check every GPU kernel against its CPU reference");
  auto filter = std::make_shared<std::string>();
  cmd->add_option("--filter", *filter, "Only kernels or cases whose name contains this text");
  cmd->callback([filter] {
    Device device;
    std::printf("device: %s\n", device.info().name.c_str());
    auto summaries = conformance::run_cases(device, *filter);
    if (summaries.empty())
      throw std::runtime_error("no conformance case matches '" + *filter + "'");
    conformance::print_table(summaries);
    size_t cases = 0, failed = 0;
    for (const auto& s : summaries) {
      cases += s.cases;
      failed += s.failed_cases;
    }
    std::printf("%zu passed, %zu failed\n", cases - failed, failed);
    if (device.validation_errors())
      throw std::runtime_error(std::to_string(device.validation_errors()) +
                               " Vulkan validation errors");
    if (failed) throw std::runtime_error(std::to_string(failed) + " conformance cases failed");
  });
}

}  // namespace vkg::cli
