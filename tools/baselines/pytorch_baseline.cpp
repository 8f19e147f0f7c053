#include "tools/baselines/pytorch_baseline.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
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

// `environment`: "NAME=value " assignments for the script's shell command, or empty.
Run run_script(const std::string& environment, const std::string& python, const std::string& script,
               unsigned threads) {
  std::string command = environment + quoted(python) + " " + quoted(script) + " --threads " +
                        std::to_string(threads) + " 2>&1";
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

// The script's JSON, or nullopt with `note` saying what went wrong.
std::optional<nlohmann::json> figures_of(const Run& run, const std::string& python,
                                         std::string& note) {
  if (run.status != 0) {
    note = "PyTorch baseline failed (" + python + ", exit " + std::to_string(run.status) +
           "): " + run.last_line;
    return std::nullopt;
  }
  nlohmann::json j = nlohmann::json::parse(run.last_line, nullptr, false);
  for (const char* key : {"train_step_ms", "train_windows_per_s", "inference_ms_per_window",
                          "inference_windows_per_s"})
    if (j.is_discarded() || !j.contains(key) || !j[key].is_number()) {
      note = "PyTorch baseline printed no figures (" + python + "): " + run.last_line;
      return std::nullopt;
    }
  return j;
}

PytorchFigures measure(const std::string& script) {
  PytorchFigures f;
  // Debian's python3-torch lives under /usr/bin/python3, which a python3 earlier on PATH
  // (a virtual environment, pyenv) may hide.
  std::vector<std::string> interpreters;
  if (const char* p = std::getenv("VKG_TORCH_PYTHON")) interpreters.push_back(p);
  interpreters.push_back("python3");
  interpreters.push_back("/usr/bin/python3");
  if (!std::filesystem::is_regular_file(script)) {
    f.note = "no PyTorch baseline: " + script +
             " not found (--pytorch-baseline or VKG_PYTORCH_BASELINE names it)";
    return f;
  }
  unsigned threads = bench_threads();
  f.note = "no PyTorch: python3-torch is not installed (" + script + " needs it)";
  for (const std::string& python : interpreters) {
    Run run = run_script("", python, script, threads);
    if (run.status == kNoTorch || run.status == 127) continue;
    std::optional<nlohmann::json> spinning = figures_of(run, python, f.note);
    if (!spinning) return f;
    // libgomp's threads spin while they wait; where other work shares the cores that costs
    // PyTorch several times its speed. Unless the caller chose a policy, it also runs with passive
    // waiting, and each figure is the better of the two.
    std::optional<nlohmann::json> passive;
    if (!std::getenv("OMP_WAIT_POLICY")) {
      std::string ignored;
      passive = figures_of(run_script("OMP_WAIT_POLICY=PASSIVE ", python, script, threads), python,
                           ignored);
    }
    auto best = [&](const char* rate) -> const nlohmann::json& {
      return passive && (*passive)[rate].get<double>() > (*spinning)[rate].get<double>()
                 ? *passive
                 : *spinning;
    };
    const nlohmann::json& train = best("train_windows_per_s");
    const nlohmann::json& infer = best("inference_windows_per_s");
    f.measured = true;
    f.train_step_seconds = train["train_step_ms"].get<double>() * 1e-3;
    f.train_windows_per_s = train["train_windows_per_s"].get<double>();
    f.inference_window_seconds = infer["inference_ms_per_window"].get<double>() * 1e-3;
    f.inference_windows_per_s = infer["inference_windows_per_s"].get<double>();
    auto policy = [&](const nlohmann::json& j) {
      return passive && &j == &*passive ? "passive" : "default";
    };
    f.note = "PyTorch " + spinning->value("torch", std::string("?")) + " (" + python + "), " +
             std::to_string(spinning->value("threads", 0)) + " threads, OpenMP waiting " +
             policy(train) + " (training) / " + policy(infer) + " (inference), load average " +
             load_text(*spinning) + " (before, after)";
    return f;
  }
  return f;
}

}  // namespace

const PytorchFigures& pytorch_figures(const std::string& script) {
  static const PytorchFigures figures = measure(script);
  return figures;
}

}  // namespace vkg::bench
