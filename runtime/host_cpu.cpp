#include "runtime/host_cpu.h"

#include <cstdlib>
#include <cstring>
#include <fstream>

namespace vkg {
namespace {

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    size_t begin = line.find_first_not_of(" \t", colon + 1);
    return begin == std::string::npos ? "unknown" : line.substr(begin);
  }
  return "unknown";
}

// Mesa's GALLIUM_OVERRIDE_CPU_CAPS names the level to pretend the CPU stops at ("avx" keeps
// AVX and AVX2 and drops AVX-512; "sse4.1" drops AVX).
VectorIsa override_cap(VectorIsa isa) {
  const char* value = std::getenv("GALLIUM_OVERRIDE_CPU_CAPS");
  if (!value) return isa;
  VectorIsa cap = isa;
  if (!std::strcmp(value, "avx"))
    cap = VectorIsa::Avx2;
  else if (!std::strcmp(value, "sse4.1"))
    cap = VectorIsa::Sse41;
  else if (!std::strcmp(value, "nosse") || !std::strcmp(value, "sse") ||
           !std::strcmp(value, "sse2") || !std::strcmp(value, "sse3") ||
           !std::strcmp(value, "ssse3"))
    cap = VectorIsa::Baseline;
  return isa < cap ? isa : cap;
}

HostCpu detect() {
  HostCpu cpu;
  cpu.model = cpu_model();
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  // Each level is reached by its defining extension (AVX-512 by F); FMA and the AVX-512
  // subsets are reported but define no level of their own.
  struct Extension {
    const char* name;
    bool present;
    VectorIsa level;
  };
  const Extension extensions[] = {
      {"SSE4.1", bool(__builtin_cpu_supports("sse4.1")), VectorIsa::Sse41},
      {"AVX", bool(__builtin_cpu_supports("avx")), VectorIsa::Avx},
      {"AVX2", bool(__builtin_cpu_supports("avx2")), VectorIsa::Avx2},
      {"FMA", bool(__builtin_cpu_supports("fma")), VectorIsa::Baseline},
      {"AVX-512F", bool(__builtin_cpu_supports("avx512f")), VectorIsa::Avx512},
      {"AVX-512VL", bool(__builtin_cpu_supports("avx512vl")), VectorIsa::Baseline},
      {"AVX-512BW", bool(__builtin_cpu_supports("avx512bw")), VectorIsa::Baseline},
      {"AVX-512DQ", bool(__builtin_cpu_supports("avx512dq")), VectorIsa::Baseline},
  };
  for (const Extension& e : extensions) {
    if (!e.present) continue;
    cpu.vector_extensions.emplace_back(e.name);
    if (e.level > cpu.cpu_isa) cpu.cpu_isa = e.level;
  }
#endif
  cpu.driver_isa = override_cap(cpu.cpu_isa);
  return cpu;
}

}  // namespace

const HostCpu& host_cpu() {
  static const HostCpu cpu = detect();
  return cpu;
}

const char* isa_name(VectorIsa isa) {
  switch (isa) {
    case VectorIsa::Avx512:
      return "AVX-512";
    case VectorIsa::Avx2:
      return "AVX2";
    case VectorIsa::Avx:
      return "AVX";
    case VectorIsa::Sse41:
      return "SSE4.1";
    case VectorIsa::Baseline:
      break;
  }
  return "baseline";
}

std::string lavapipe_settings() {
  std::string settings;
  for (const char* name : {"LP_NUM_THREADS", "LP_NATIVE_VECTOR_WIDTH", "GALLIUM_OVERRIDE_CPU_CAPS"})
    if (const char* value = std::getenv(name)) {
      if (!settings.empty()) settings += ' ';
      settings.append(name).append("=").append(value);
    }
  return settings.empty() ? "defaults" : settings;
}

std::string describe_host_cpu() {
  const HostCpu& cpu = host_cpu();
  std::string extensions;
  for (const std::string& e : cpu.vector_extensions) {
    if (!extensions.empty()) extensions += ' ';
    extensions += e;
  }
  return cpu.model + " (" +
         (extensions.empty() ? std::string("no vector extensions") : extensions) +
         "); lavapipe targets " + isa_name(cpu.driver_isa) + ", settings: " + lavapipe_settings();
}

}  // namespace vkg
