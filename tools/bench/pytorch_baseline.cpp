#include "tools/bench/pytorch_baseline.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace vkg::bench {
namespace {

// The script's exit code when torch does not import (CTest's skip code).
constexpr int kNoTorch = 77;

unsigned bench_threads() {
  if (const char* lp = std::getenv("LP_NUM_THREADS"); lp && std::atoi(lp) > 0)
    return unsigned(std::atoi(lp));
  return std::max(1u, std::thread::hardware_concurrency());
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Run {
  int status = -1;  // exit code, -1 when it did not exit normally
  std::string last_line;
};

Run run_script(const std::string& python, const std::string& script, unsigned threads) {
  std::string command =
      quoted(python) + " " + quoted(script) + " --threads " + std::to_string(threads) + " 2>&1";
  Run run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::string line;
  for (int c; (c = std::fgetc(pipe)) != EOF;) {
    if (c != '\n') {
      line += char(c);
    } else if (!line.empty()) {
      run.last_line = std::move(line);
      line.clear();
    }
  }
  if (!line.empty()) run.last_line = line;
  int status = pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string load_text(const nlohmann::json& j) {
  if (!j.contains("load_average") || !j["load_average"].is_array()) return "?";
  std::string out;
  for (const auto& v : j["load_average"]) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", v.get<double>());
    out += (out.empty() ? "" : " / ") + std::string(text);
  }
  return out;
}

PytorchFigures measure() {
  PytorchFigures f;
  const char* script_env = std::getenv("VKG_PYTORCH_BASELINE");
  std::string script = script_env ? script_env : VKG_PYTORCH_BASELINE_SCRIPT;
  // Debian's python3-torch lives under /usr/bin/python3, which a python3 earlier on PATH
  // (a virtual environment, pyenv) may hide.
  std::vector<std::string> interpreters;
  if (const char* p = std::getenv("VKG_TORCH_PYTHON")) interpreters.push_back(p);
  interpreters.push_back("python3");
  interpreters.push_back("/usr/bin/python3");
  if (!std::filesystem::is_regular_file(script)) {
    f.note = "no PyTorch baseline: " + script + " not found (VKG_PYTORCH_BASELINE names it)";
    return f;
  }
  unsigned threads = bench_threads();
  f.note = "no PyTorch: python3-torch is not installed (" + script + " needs it)";
  for (const std::string& python : interpreters) {
    Run run = run_script(python, script, threads);
    if (run.status == kNoTorch || run.status == 127) continue;
    if (run.status != 0) {
      f.note = "PyTorch baseline failed (" + python + ", exit " + std::to_string(run.status) +
               "): " + run.last_line;
      return f;
    }
    nlohmann::json j = nlohmann::json::parse(run.last_line, nullptr, false);
    if (j.is_discarded() || !j.contains("train_step_ms") ||
        !j.contains("inference_ms_per_window")) {
      f.note = "PyTorch baseline printed no figures (" + python + "): " + run.last_line;
      return f;
    }
    f.measured = true;
    f.train_step_seconds = j["train_step_ms"].get<double>() * 1e-3;
    f.train_windows_per_s = j["train_windows_per_s"].get<double>();
    f.inference_window_seconds = j["inference_ms_per_window"].get<double>() * 1e-3;
    f.inference_windows_per_s = j["inference_windows_per_s"].get<double>();
    f.note = "PyTorch " + j.value("torch", std::string("?")) + " (" + python + "), " +
             std::to_string(j.value("threads", 0)) + " threads, load average " + load_text(j) +
             " (before, after)";
    return f;
  }
  return f;
}

}  // namespace

const PytorchFigures& pytorch_figures() {
  static const PytorchFigures figures = measure();
  return figures;
}

}  // namespace vkg::bench
