// vkgesture-baselines: the GPU rows of `vkgesture bench`, each beside a CPU baseline that is
// no part of the product: Eigen's GEMM built for this host (-march=native, OpenMP, all cores)
// and the same network in PyTorch (python/pytorch_baseline.py, when torch imports). Built
// apart so that the vkgesture binary runs on any x86-64 CPU and names no path of the source
// tree. The script is --pytorch-baseline, else VKG_PYTORCH_BASELINE, else the copy CMake
// puts beside this executable (python/pytorch_baseline.py in its folder).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>

#include "io/error.h"
#include "tools/baselines/eigen_baseline.h"
#include "tools/baselines/pytorch_baseline.h"
#include "tools/bench/bench.h"
#include "tools/guarded_main.h"

namespace vkg::bench {
namespace {

constexpr const char* kPytorchTraining = "model/pytorch/reconstruction_step/batch 16";
constexpr const char* kPytorchInference = "model/pytorch/inference_window/batch 1";

void run_eigen(benchmark::State& state, GemmRow row) {
  EigenGemm gemm(int(row.m), int(row.n), int(row.k), row.trans_a, row.trans_b);
  gemm.run();
  for (auto _ : state) gemm.run();
  state.counters["GFLOP/s"] = rate(2.0 * row.m * row.n * row.k * 1e-9);
}

void register_eigen_benchmarks() {
  for (const GemmRow& row : gemm_rows()) {
    std::string base = std::string("gemm/eigen/") + row.name;
    benchmark::RegisterBenchmark(base.c_str(), run_eigen, row)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    set_baseline(std::string("gemm/vulkan/") + row.name, "GFLOP/s", base);
    set_baseline_note(base, EigenGemm::describe());
  }
}

// The PyTorch figures, measured once by the script, reported as one iteration of the
// script's time per step so the table can set them beside ours.
bool pytorch_measured(benchmark::State& state, const std::string& script) {
  const PytorchFigures& f = pytorch_figures(script);
  set_baseline_note(kPytorchTraining, f.note);
  set_baseline_note(kPytorchInference, f.note);
  if (!f.measured) state.SkipWithError(f.note.c_str());
  return f.measured;
}

void pytorch_training(benchmark::State& state, const std::string& script) {
  if (!pytorch_measured(state, script)) return;
  const PytorchFigures& f = pytorch_figures(script);
  for (auto _ : state) state.SetIterationTime(f.train_step_seconds);
  state.counters["windows/s"] = f.train_windows_per_s;
  state.counters["GFLOP/s"] = f.train_windows_per_s * 3 * kModelForwardGflop;
}

void pytorch_inference(benchmark::State& state, const std::string& script) {
  if (!pytorch_measured(state, script)) return;
  const PytorchFigures& f = pytorch_figures(script);
  for (auto _ : state) state.SetIterationTime(f.inference_window_seconds);
  state.counters["windows/s"] = f.inference_windows_per_s;
}

void register_pytorch_benchmarks(const std::string& script) {
  using Run = void (*)(benchmark::State&, const std::string&);
  for (auto [name, fn] : {std::pair<const char*, Run>{kPytorchTraining, pytorch_training},
                          std::pair<const char*, Run>{kPytorchInference, pytorch_inference}})
    benchmark::RegisterBenchmark(name, fn, script)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(1);
  set_baseline(kModelTraining, "windows/s", kPytorchTraining);
  set_baseline(kModelTraining, "GFLOP/s", kPytorchTraining);
  set_baseline(kModelInference, "windows/s", kPytorchInference);
}

// The script named on the command line or in the environment, else the copy beside us.
std::string pytorch_script(const std::string& option) {
  if (!option.empty()) return option;
  if (const char* env = std::getenv("VKG_PYTORCH_BASELINE")) return env;
  std::error_code error;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  return (self.parent_path() / "python" / "pytorch_baseline.py").string();
}

}  // namespace
}  // namespace vkg::bench

int run(int argc, char** argv) {
  CLI::App app{
      "vkgesture-baselines: the GPU rows of `vkgesture bench` beside Eigen (GEMM) and PyTorch "
      "(the model) on this CPU"};
  std::string script_option;
  app.add_option("--pytorch-baseline", script_option,
                 "The PyTorch baseline script (default: VKG_PYTORCH_BASELINE, else "
                 "python/pytorch_baseline.py beside this executable)");
  vkg::bench::add_bench_options(app, [&script_option] {
    vkg::bench::register_device_benchmarks();
    vkg::bench::register_eigen_benchmarks();
    vkg::bench::register_pytorch_benchmarks(vkg::bench::pytorch_script(script_option));
  });
  // Exit codes as vkgesture's: 2 for a command line or input we cannot use, 1 otherwise.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const vkg::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

int main(int argc, char** argv) {
  return vkg::cli::guarded_main([&] { return run(argc, argv); });
}
