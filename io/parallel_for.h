#pragma once
// Independent jobs over every core: body(i) for each i in [0, count), each on one of up to
// `workers` threads (0: one per core). After all have run, the exception of the lowest failing
// index is rethrown, so which error a caller sees does not depend on scheduling.
#include <cstddef>
#include <functional>

namespace vkg::io {

void parallel_for(size_t count, const std::function<void(size_t)>& body, unsigned workers = 0);

// The threads parallel_for(count, …, workers) uses.
unsigned parallel_workers(size_t count, unsigned workers = 0);

}  // namespace vkg::io
