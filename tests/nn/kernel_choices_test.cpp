// Kernel choices are a value of the graph that records the layers, not a process-wide
// setting: two graphs alive at once, recording the same layers with different choices,
// record different kernels (the Winograd path or the direct one, split or unsplit BatchNorm
// reductions), and the outputs agree.
#include <gtest/gtest.h>

#include <vector>

#include "conformance/conformance.h"
#include "nn/graph.h"
#include "nn/layers.h"
#include "nn/parameter_store.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::random_floats;
using testing_support::device;

void expect_close(const std::vector<float>& got, const std::vector<float>& want, float tol) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) ASSERT_NEAR(got[i], want[i], tol) << i;
}

TEST(KernelChoices, TwoGraphsRecordTheSameConv1dByWinogradAndDirectly) {
  // The decoders' geometry (3 taps, stride 1, padding 1, 16 frames), which either path
  // serves on any device once a graph chooses.
  ParameterStore store;
  Conv1d conv(store, "conv", 8, 8, 3, {1, 1, 1});
  store.allocate(device(), 3);
  const std::vector<float> x = random_floats(8 * 16, 5);
  Recording winograd_rec(device()), direct_rec(device());
  Graph winograd(winograd_rec, Pass::Eval, {.winograd = true});
  Graph direct(direct_rec, Pass::Eval, {.winograd = false});
  Value xw = winograd.input({1, 8, 16}), xd = direct.input({1, 8, 16});
  winograd.upload(xw.tensor, x);
  direct.upload(xd.tensor, x);
  Value yw = conv(winograd, xw), yd = conv(direct, xd);
  // Weight and input transforms, the batched GEMM, the output transform; one conv kernel.
  EXPECT_EQ(winograd_rec.dispatch_count(), 4u);
  EXPECT_EQ(direct_rec.dispatch_count(), 1u);
  winograd_rec.submit();
  direct_rec.submit();
  expect_close(winograd.download(yw.tensor), direct.download(yd.tensor), 1e-5f);
}

TEST(KernelChoices, TwoTrainingGraphsSplitBatchNormDifferently) {
  // One channel of 4 x 3000 values: unsplit, one workgroup per channel forward and backward;
  // in 5 stretches, statistics, finalize and apply forward, sums, reduce and apply backward.
  ParameterStore store;
  BatchNorm bn(store, "bn", 1);
  store.allocate(device(), 3);
  const std::vector<uint32_t> shape{4, 1, 3000};
  const std::vector<float> x = random_floats(4 * 3000, 6, -1.0f, 3.0f);
  const std::vector<float> dy = random_floats(4 * 3000, 7);
  Recording unsplit_rec(device()), split_rec(device());
  Graph unsplit(unsplit_rec, Pass::Train, {.reduction_splits = 1});
  Graph split(split_rec, Pass::Train, {.reduction_splits = 5});
  std::vector<std::vector<float>> y;
  for (Graph* g : {&unsplit, &split}) {
    Value in = g->input(shape);
    g->upload(in.tensor, x);
    Value out = bn(*g, in);
    g->upload(g->seed_grad(out), dy);
    g->backward();
    g->rec().submit();
    y.push_back(g->download(out.tensor));
  }
  EXPECT_EQ(unsplit_rec.dispatch_count(), 2u);
  EXPECT_EQ(split_rec.dispatch_count(), 6u);
  expect_close(y[1], y[0], 1e-5f);
}

}  // namespace
}  // namespace vkg::nn
