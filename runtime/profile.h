#pragma once
// Process-wide GPU time per dispatch label, from the timestamps of every profiled
// recording's submits; `vkgesture --profile <command>` prints it at exit.
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

namespace vkg {

class Profile {
 public:
  static Profile& global();

  void enable() { enabled_ = true; }
  bool enabled() const { return enabled_; }
  void add(const std::string& label, double milliseconds);
  // Forgets what was added so far (a benchmark's warm-up, which compiles the pipelines).
  void clear();
  // label, calls, total, mean and share of the total, longest first.
  void print(std::FILE* out) const;

 private:
  struct Entry {
    size_t calls = 0;
    double total_ms = 0;
  };
  bool enabled_ = false;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace vkg
