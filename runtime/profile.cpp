#include "runtime/profile.h"

#include <algorithm>
#include <vector>

namespace vkg {

Profile& Profile::global() {
  static Profile profile;
  return profile;
}

void Profile::add(const std::string& label, double milliseconds) {
  std::lock_guard lock(mutex_);
  Entry& e = entries_[label];
  ++e.calls;
  e.total_ms += milliseconds;
}

void Profile::clear() {
  std::lock_guard lock(mutex_);
  entries_.clear();
}

void Profile::print(std::FILE* out) const {
  std::lock_guard lock(mutex_);
  std::vector<std::pair<std::string, Entry>> rows(entries_.begin(), entries_.end());
  std::sort(rows.begin(), rows.end(),
            [](auto& a, auto& b) { return a.second.total_ms > b.second.total_ms; });
  double total = 0;
  for (auto& [label, e] : rows) total += e.total_ms;
  std::fprintf(out, "%-40s %8s %12s %10s %7s\n", "GPU time by dispatch", "calls", "total ms",
               "mean ms", "share");
  for (auto& [label, e] : rows)
    std::fprintf(out, "%-40s %8zu %12.3f %10.4f %6.1f%%\n", label.c_str(), e.calls, e.total_ms,
                 e.total_ms / double(e.calls), total > 0 ? 100.0 * e.total_ms / total : 0.0);
  std::fprintf(out, "%-40s %8s %12.3f\n", "total", "", total);
}

}  // namespace vkg
