// Adam and SGD: hand-computed first and second steps, the step-0 guard, resuming from a
// step count, and shape errors. (Ten replays of one recording against ten reference steps
// are conformance cases: conformance/optimizer_cases.cpp.)
#include <gtest/gtest.h>

#include "conformance/placed.h"
#include "nn/ops/optimizer.h"
#include "nn/reference/optimizer.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::Placed;
using testing_support::device;

TEST(Adam, TwoHandComputedSteps) {
  // p = 1, lr = 0.1, betas 0.9 / 0.999, eps 1e-8.
  // Step 1, g = 0.5: m = 0.1 * 0.5 = 0.05, v = 0.001 * 0.25 = 0.00025;
  //   m_hat = 0.05 / (1 - 0.9) = 0.5, v_hat = 0.00025 / (1 - 0.999) = 0.25;
  //   p = 1 - 0.1 * 0.5 / (sqrt(0.25) + 1e-8) = 0.9 (Adam's first step is lr * sign(g)).
  // Step 2, g = -0.5: m = 0.9 * 0.05 - 0.05 = -0.005, v = 0.999 * 0.00025 + 0.00025
  //   = 0.00049975; m_hat = -0.005 / 0.19 = -0.0263158, v_hat = 0.00049975 / 0.001999 = 0.25;
  //   p = 0.9 + 0.1 * 0.0263158 / 0.5 = 0.9052632.
  Placed p(device(), std::vector<float>{1}, {1}), g(device(), std::vector<float>{0.5f}, {1}),
      m(device(), std::vector<float>{0}, {1}), v(device(), std::vector<float>{0}, {1});
  Adam adam(device(), {0.1, 0.9, 0.999, 1e-8, 0.0});
  Recording rec(device());
  adam.record(rec, p.tensor(), g.tensor(), m.tensor(), v.tensor());
  rec.submit();  // before advance(): step 0 changes nothing
  EXPECT_EQ(p.read()[0], 1.0f);
  EXPECT_EQ(m.read()[0], 0.0f);
  adam.advance();
  rec.submit();
  EXPECT_NEAR(p.read()[0], 0.9, 1e-6);
  EXPECT_NEAR(m.read()[0], 0.05, 1e-8);
  EXPECT_NEAR(v.read()[0], 0.00025, 1e-9);
  g.write(std::vector<float>{-0.5f});
  adam.advance();
  rec.submit();
  EXPECT_EQ(adam.step(), 2u);
  EXPECT_NEAR(m.read()[0], -0.005, 1e-8);
  EXPECT_NEAR(v.read()[0], 0.00049975, 1e-9);
  EXPECT_NEAR(p.read()[0], 0.9 + 0.1 * (0.005 / 0.19) / 0.5, 1e-6);
}

TEST(Adam, WeightDecayIsAddedToTheGradient) {
  // torch.optim.Adam's L2 decay: g = 0 + 0.5 * p with p = 1 is the step above: p -> 0.9.
  Placed p(device(), std::vector<float>{1}, {1}), g(device(), std::vector<float>{0}, {1}),
      m(device(), std::vector<float>{0}, {1}), v(device(), std::vector<float>{0}, {1});
  Adam adam(device(), {0.1, 0.9, 0.999, 1e-8, 0.5});
  Recording rec(device());
  adam.record(rec, p.tensor(), g.tensor(), m.tensor(), v.tensor());
  adam.advance();
  rec.submit();
  EXPECT_NEAR(p.read()[0], 0.9, 1e-6);
}

TEST(Adam, ResumesWithTheBiasCorrectionsOfItsStep) {
  // After set_completed_steps(5) the next step is 6, as the reference's step 6 from the
  // same moments.
  std::vector<float> p0 = {0.3f, -1.2f, 2.0f}, g0 = {0.1f, -0.4f, 0.25f},
                     m0 = {0.02f, -0.1f, 0.05f}, v0 = {0.001f, 0.02f, 0.004f};
  Placed p(device(), p0, {3}), g(device(), g0, {3}), m(device(), m0, {3}), v(device(), v0, {3});
  AdamOptions options{1e-2, 0.9, 0.999, 1e-8, 0.0};
  Adam adam(device(), options);
  adam.set_completed_steps(5);
  Recording rec(device());
  adam.record(rec, p.tensor(), g.tensor(), m.tensor(), v.tensor());
  adam.advance();
  rec.submit();
  std::vector<double> rp(p0.begin(), p0.end()), rg(g0.begin(), g0.end()), rm(m0.begin(), m0.end()),
      rv(v0.begin(), v0.end());
  reference::adam_step(rp, rg, rm, rv, 6, options);
  std::vector<float> got = p.read();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], rp[i], 1e-6) << i;
}

TEST(Sgd, HandComputedStepsWithAndWithoutMomentum) {
  // p = 1, g = 0.5, lr = 0.1. Momentum 0.9: b1 = g = 0.5, p = 0.95; b2 = 0.9 * 0.5 + 0.5
  // = 0.95, p = 0.95 - 0.095 = 0.855. No momentum: p = 0.95, then 0.9.
  Placed p(device(), std::vector<float>{1}, {1}), g(device(), std::vector<float>{0.5f}, {1}),
      b(device(), std::vector<float>{-7}, {1});
  Sgd with(device(), {0.1, 0.9, 0.0});
  Recording rec(device());
  with.record(rec, p.tensor(), g.tensor(), b.tensor());
  with.advance();
  rec.submit();
  EXPECT_NEAR(p.read()[0], 0.95, 1e-7);
  EXPECT_NEAR(b.read()[0], 0.5, 1e-7);
  with.advance();
  rec.submit();
  EXPECT_NEAR(p.read()[0], 0.855, 1e-7);
  EXPECT_NEAR(b.read()[0], 0.95, 1e-7);

  Placed q(device(), std::vector<float>{1}, {1});
  Sgd plain(device(), {0.1, 0.0, 0.0});
  Recording rec2(device());
  plain.record(rec2, q.tensor(), g.tensor());
  for (double want : {0.95, 0.9}) {
    plain.advance();
    rec2.submit();
    EXPECT_NEAR(q.read()[0], want, 1e-7);
  }
}

TEST(Optimizer, RejectsMismatchedSizes) {
  Placed a(device(), std::vector<float>(4), {4}), b(device(), std::vector<float>(3), {3});
  Adam adam(device(), {});
  Sgd sgd(device(), {0.1, 0.9, 0.0});
  Recording rec(device());
  EXPECT_THROW(adam.record(rec, a.tensor(), b.tensor(), a.tensor(), a.tensor()),
               std::invalid_argument);
  EXPECT_THROW(sgd.record(rec, a.tensor(), a.tensor()), std::invalid_argument);  // no buffer
}

}  // namespace
}  // namespace vkg::nn
