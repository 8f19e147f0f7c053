#pragma once
// What an executable's main() runs its work in: anything that escapes the work's own handlers
// (setting the command line up, printing a profile) is a failure of ours, reported as one
// `error:` line with exit code 1, like every other failure.
#include <cstdio>
#include <exception>

namespace vkg::cli {

template <class Work>
int guarded_main(const Work& work) noexcept {
  try {
    return work();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  } catch (...) {
    std::fputs("error: unknown failure\n", stderr);
  }
  return 1;
}

}  // namespace vkg::cli
