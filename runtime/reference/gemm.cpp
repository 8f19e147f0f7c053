#include "runtime/reference/gemm.h"

#include <cmath>

namespace vkg::reference {

std::vector<double> gemm(const GemmShape& s, std::span<const float> a, std::span<const float> b,
                         std::span<const float> c, std::vector<double>* magnitude) {
  uint32_t lda = s.lda ? s.lda : (s.trans_a ? s.m : s.k);
  uint32_t ldb = s.ldb ? s.ldb : (s.trans_b ? s.k : s.n);
  uint32_t ldc = s.ldc ? s.ldc : s.n;
  std::vector<double> out(c.begin(), c.end());
  if (magnitude) magnitude->assign(c.size(), 0.0);
  for (uint32_t batch = 0; batch < s.batch; ++batch) {
    size_t base_a = s.offset_a + size_t(batch) * s.stride_a;
    size_t base_b = s.offset_b + size_t(batch) * s.stride_b;
    size_t base_c = s.offset_c + size_t(batch) * s.stride_c;
    for (uint32_t i = 0; i < s.m; ++i)
      for (uint32_t j = 0; j < s.n; ++j) {
        double sum = 0, abs_sum = 0;
        for (uint32_t k = 0; k < s.k; ++k) {
          double x = a[base_a + (s.trans_a ? size_t(k) * lda + i : size_t(i) * lda + k)];
          double y = b[base_b + (s.trans_b ? size_t(j) * ldb + k : size_t(k) * ldb + j)];
          sum += x * y;
          abs_sum += std::abs(x * y);
        }
        size_t at = base_c + size_t(i) * ldc + j;
        double prior = s.beta == 0.0f ? 0.0 : double(s.beta) * c[at];
        out[at] = double(s.alpha) * sum + prior;
        if (magnitude) (*magnitude)[at] = std::abs(double(s.alpha)) * abs_sum + std::abs(prior);
      }
  }
  return out;
}

}  // namespace vkg::reference
