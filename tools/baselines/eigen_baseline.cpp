#include "tools/baselines/eigen_baseline.h"

#include <benchmark/benchmark.h>

#include <Eigen/Core>

namespace vkg::bench {

using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct EigenGemm::Impl {
  RowMajor a, b, c;
  bool trans_a, trans_b;
};

EigenGemm::EigenGemm(int m, int n, int k, bool trans_a, bool trans_b)
    : impl_(std::make_unique<Impl>()) {
  impl_->a = trans_a ? RowMajor::Random(k, m) : RowMajor::Random(m, k);
  impl_->b = trans_b ? RowMajor::Random(n, k) : RowMajor::Random(k, n);
  impl_->c = RowMajor::Zero(m, n);
  impl_->trans_a = trans_a;
  impl_->trans_b = trans_b;
}

EigenGemm::~EigenGemm() = default;

void EigenGemm::run() {
  Impl& g = *impl_;
  if (g.trans_a && g.trans_b)
    g.c.noalias() = g.a.transpose() * g.b.transpose();
  else if (g.trans_a)
    g.c.noalias() = g.a.transpose() * g.b;
  else if (g.trans_b)
    g.c.noalias() = g.a * g.b.transpose();
  else
    g.c.noalias() = g.a * g.b;
  benchmark::DoNotOptimize(g.c.data());
  benchmark::ClobberMemory();
}

int EigenGemm::threads() {
  return Eigen::nbThreads();
}

std::string EigenGemm::describe() {
  return "Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +
         std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION) + ", " +
         std::to_string(threads()) + " threads, built with -march=" VKG_BASELINES_ARCH " (" +
         Eigen::SimdInstructionSetsInUse() + ")";
}

}  // namespace vkg::bench
