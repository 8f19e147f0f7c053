#include "io/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace vkg::io {

unsigned parallel_workers(size_t count, unsigned workers) {
  if (workers == 0) workers = std::thread::hardware_concurrency();
  return unsigned(std::clamp<size_t>(workers, 1, std::max<size_t>(count, 1)));
}

void parallel_for(size_t count, const std::function<void(size_t)>& body, unsigned workers) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < count; i = next++) {
      try {
        body(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < parallel_workers(count, workers); ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace vkg::io
