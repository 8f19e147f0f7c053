// LeakyReLU / ReLU: hand-computed values, the backward kernel against finite differences of
// the CPU forward reference, and element-count errors.
#include <gtest/gtest.h>

#include "conformance/conformance.h"
#include "nn/ops/eltwise.h"
#include "nn/reference/eltwise.h"
#include "tests/common/finite_difference.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using testing_support::device;

std::vector<float> forward(const std::vector<float>& x, float slope) {
  uint32_t n = uint32_t(x.size());
  Buffer gx = Buffer::of<float>(device(), x), gy(device(), n * 4);
  Recording rec(device());
  record_leaky_relu(rec, Tensor(gx, {n}), Tensor(gy, {n}), slope);
  rec.submit();
  return gy.download<float>();
}

TEST(LeakyRelu, KnownValues) {
  // Positive inputs pass; negative ones are scaled by the slope (0.2), or zeroed (ReLU).
  EXPECT_EQ(forward({-2.0f, -0.5f, 0.0f, 1.5f}, 0.2f),
            (std::vector<float>{-0.4f, -0.1f, 0.0f, 1.5f}));
  EXPECT_EQ(forward({-2.0f, 3.0f}, 0.0f), (std::vector<float>{0.0f, 3.0f}));
}

TEST(LeakyRelu, BackwardMatchesFiniteDifferences) {
  const uint32_t n = 200;
  for (float slope : {0.2f, 0.0f}) {
    // Inputs at least 0.05 away from the kink at 0, where the derivative jumps.
    std::vector<float> x = conformance::random_floats(n, 11, -2.0f, 2.0f);
    for (float& v : x)
      if (std::abs(v) < 0.05f) v += v < 0 ? -0.05f : 0.05f;
    std::vector<double> w = testing_support::loss_weights(n, 12);
    std::vector<float> dy(w.begin(), w.end());

    Buffer gx = Buffer::of<float>(device(), x), gdy = Buffer::of<float>(device(), dy),
           gdx(device(), n * 4);
    Recording rec(device());
    record_leaky_relu_backward(rec, Tensor(gx, {n}), Tensor(gdy, {n}), Tensor(gdx, {n}), slope);
    rec.submit();
    std::vector<float> dx = gdx.download<float>();

    std::vector<double> w_rounded(dy.begin(), dy.end());
    auto loss = [&](std::span<const double> xs) {
      std::vector<float> xf(xs.begin(), xs.end());
      return testing_support::weighted_sum(reference::leaky_relu(xf, slope), w_rounded);
    };
    std::vector<double> analytic(dx.begin(), dx.end());
    auto check = testing_support::check_gradient(loss, std::vector<double>(x.begin(), x.end()),
                                                 analytic, 1e-3, n);
    EXPECT_LT(check.max_rel_error, 1e-4) << "slope " << slope;
    EXPECT_EQ(check.checked, n);
  }
}

TEST(LeakyRelu, MismatchedSizesAreClearErrors) {
  Buffer a(device(), 64), b(device(), 64);
  Recording rec(device());
  try {
    record_leaky_relu(rec, Tensor(a, {16}), Tensor(b, {8}), 0.2f);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "leaky_relu: y has 8 elements, x has 16");
  }
}

}  // namespace
}  // namespace vkg::nn
