#pragma once
// The CPU baseline: Eigen's float GEMM on all cores. Its source is built with -march=native
// (or VKG_BASELINES_ARCH) and OpenMP, in vkgesture-baselines only, so that the vkgesture binary
// stays portable.
#include <memory>
#include <string>

namespace vkg::bench {

class EigenGemm {
 public:
  EigenGemm(int m, int n, int k, bool trans_a, bool trans_b);
  ~EigenGemm();
  void run();
  static int threads();
  // Version, threads, -march and the SIMD instruction sets Eigen uses, for the table.
  static std::string describe();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkg::bench
