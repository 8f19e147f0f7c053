#pragma once
// The CPU this process runs on, as a CPU Vulkan driver's code generator sees it. lavapipe
// compiles every shader for the host with LLVM, so its speed (and the register tiles that win
// on it) depends on the vector extensions it may use: the CPU's, narrowed by Mesa's
// GALLIUM_OVERRIDE_CPU_CAPS when that is set.
#include <string>
#include <vector>

namespace vkg {

// The widest vector extension level a code generator targets, in increasing order.
enum class VectorIsa { Baseline, Sse41, Avx, Avx2, Avx512 };

struct HostCpu {
  std::string model;                           // /proc/cpuinfo's "model name"; "unknown" if none
  std::vector<std::string> vector_extensions;  // what the CPU has: "AVX2", "FMA", "AVX-512F", ...
  VectorIsa cpu_isa = VectorIsa::Baseline;     // the CPU's widest level
  VectorIsa driver_isa = VectorIsa::Baseline;  // lavapipe's: cpu_isa, capped by the override
};

const HostCpu& host_cpu();
const char* isa_name(VectorIsa isa);  // "AVX-512", "AVX2", ...
// The lavapipe settings that change its code or its threads, as "NAME=value" for each one set
// ("LP_NUM_THREADS=2 LP_NATIVE_VECTOR_WIDTH=512"), or "defaults".
std::string lavapipe_settings();
// One line for a benchmark table: the model, its extensions, what lavapipe targets and its
// settings.
std::string describe_host_cpu();

}  // namespace vkg
