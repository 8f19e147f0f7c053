// Concat / split along channels, repeat over time, reshape as a view: hand-computed
// layouts, backward against finite differences, shape errors.
#include <gtest/gtest.h>

#include "conformance/conformance.h"
#include "conformance/placed.h"
#include "nn/ops/concat.h"
#include "nn/reference/concat.h"
#include "nn/reference/widen.h"
#include "tests/common/finite_difference.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::Placed;
using reference::widen;
using testing_support::device;

TEST(Concat, ChannelsInterleavePerBatchEntry) {
  // a: N=2, C=1, T=2 = [[1 2]], [[3 4]];  b: N=2, C=2, T=2 = [[5 6][7 8]], [[9 10][11 12]].
  // cat(dim=1) puts each batch entry's a-rows before its b-rows:
  //   n=0: 1 2 | 5 6 7 8     n=1: 3 4 | 9 10 11 12
  Placed a(device(), std::vector<float>{1, 2, 3, 4}, {2, 1, 2}),
      b(device(), std::vector<float>{5, 6, 7, 8, 9, 10, 11, 12}, {2, 2, 2}),
      y(device(), std::vector<float>(12), {2, 3, 2});
  Recording rec(device());
  record_concat(rec, {a.tensor(), b.tensor()}, y.tensor());
  rec.submit();
  EXPECT_EQ(y.read(), (std::vector<float>{1, 2, 5, 6, 7, 8, 3, 4, 9, 10, 11, 12}));

  // split is the inverse; accumulating adds onto what the parts hold.
  Placed da(device(), std::vector<float>(4, 100.0f), {2, 1, 2}),
      db(device(), std::vector<float>(8), {2, 2, 2});
  Recording back(device());
  record_split(back, y.tensor(), {da.tensor(), db.tensor()}, true);
  back.submit();
  EXPECT_EQ(da.read(), (std::vector<float>{101, 102, 103, 104}));
  EXPECT_EQ(db.read(), (std::vector<float>{5, 6, 7, 8, 9, 10, 11, 12}));
}

TEST(Concat, PartsOfOneBatchEntryNeedNoBarrierBetweenThem) {
  // With N = 1 each part's copy writes only its own slice of y, so the recorder sees
  // disjoint ranges; with N = 2 the slices interleave and the copies are ordered. y starts
  // 16 bytes into its buffer and b's slice 16 bytes after that, on the binding alignment
  // (an unaligned slice would bind from the aligned byte before it, overlapping a's).
  if (device().info().min_storage_buffer_offset_alignment > 16)
    GTEST_SKIP() << "needs a storage-buffer offset alignment of 16 bytes at most";
  for (uint32_t n : {1u, 2u}) {
    Placed a(device(), std::vector<float>(n * 4, 1.0f), {n, 2, 2}),
        b(device(), std::vector<float>(n * 6, 2.0f), {n, 3, 2}),
        y(device(), std::vector<float>(n * 10), {n, 5, 2}, 4);
    Recording rec(device());
    record_concat(rec, {a.tensor(), b.tensor()}, y.tensor());
    EXPECT_EQ(rec.barrier_count(), n == 1 ? 0u : 1u) << "N = " << n;
    rec.submit();
    std::vector<float> row = {1, 1, 1, 1, 2, 2, 2, 2, 2, 2}, want;
    for (uint32_t i = 0; i < n; ++i) want.insert(want.end(), row.begin(), row.end());
    EXPECT_EQ(y.read(), want);
  }
}

TEST(Concat, RepeatOverTimeAndItsSum) {
  // x = [[7, -1]] (N=1, C=2), T=3: y = [[7 7 7], [-1 -1 -1]].
  Placed x(device(), std::vector<float>{7, -1}, {1, 2}),
      y(device(), std::vector<float>(6), {1, 2, 3});
  Recording rec(device());
  record_repeat_time(rec, x.tensor(), y.tensor());
  rec.submit();
  EXPECT_EQ(y.read(), (std::vector<float>{7, 7, 7, -1, -1, -1}));
  // dy = [[1 2 3], [4 5 6]] -> dx = [6, 15].
  Placed dy(device(), std::vector<float>{1, 2, 3, 4, 5, 6}, {1, 2, 3}),
      dx(device(), std::vector<float>(2), {1, 2});
  Recording back(device());
  record_repeat_time_backward(back, dy.tensor(), dx.tensor());
  back.submit();
  EXPECT_EQ(dx.read(), (std::vector<float>{6, 15}));
}

TEST(Concat, ReshapeIsAViewOfTheSameElements) {
  // The audio encoder's C x H x W -> C x (H * W): row-major, so element (c, h, w) stays at
  // c * H * W + h * W + w; no kernel, same buffer and offset.
  Placed t(device(), std::vector<float>(256 * 32 * 2), {1, 256, 32, 2}, 5);
  Tensor v = t.tensor().view({1, 256, 64});
  EXPECT_EQ(v.buffer, t.tensor().buffer);
  EXPECT_EQ(v.offset, 5u);
  EXPECT_EQ(v.shape, (std::vector<uint32_t>{1, 256, 64}));
  EXPECT_THROW(t.tensor().view({1, 256, 63}), std::invalid_argument);
}

TEST(Concat, BackwardsMatchFiniteDifferences) {
  // split as concat's backward, and repeat's backward, against central differences of the
  // double forward references on random weighted sums.
  const uint32_t n = 3, c1 = 4, c2 = 2, t = 5;
  std::vector<float> wf = conformance::random_floats(n * (c1 + c2) * t, 1);
  Placed dy(device(), wf, {n, c1 + c2, t}),
      da(device(), std::vector<float>(n * c1 * t), {n, c1, t}),
      db(device(), std::vector<float>(n * c2 * t), {n, c2, t});
  Recording rec(device());
  record_split(rec, dy.tensor(), {da.tensor(), db.tensor()});
  rec.submit();
  std::vector<double> w = widen(wf), a = widen(conformance::random_floats(n * c1 * t, 2)),
                      b = widen(conformance::random_floats(n * c2 * t, 3));
  const uint32_t channels[] = {c1, c2};
  auto loss_a = [&](std::span<const double> v) {
    return testing_support::weighted_sum(reference::concat_channels({v, b}, channels, n, t), w);
  };
  auto loss_b = [&](std::span<const double> v) {
    return testing_support::weighted_sum(reference::concat_channels({a, v}, channels, n, t), w);
  };
  auto ca = testing_support::check_gradient(loss_a, a, widen(da.read()));
  auto cb = testing_support::check_gradient(loss_b, b, widen(db.read()));
  EXPECT_LT(ca.max_rel_error, 1e-6);
  EXPECT_LT(cb.max_rel_error, 1e-6);

  std::vector<float> wr = conformance::random_floats(n * c1 * t, 4);
  Placed rdy(device(), wr, {n, c1, t}), rdx(device(), std::vector<float>(n * c1), {n, c1});
  Recording rrec(device());
  record_repeat_time_backward(rrec, rdy.tensor(), rdx.tensor());
  rrec.submit();
  std::vector<double> wrd = widen(wr), x = widen(conformance::random_floats(n * c1, 5));
  auto loss_r = [&](std::span<const double> v) {
    return testing_support::weighted_sum(reference::repeat_time(v, t), wrd);
  };
  auto cr = testing_support::check_gradient(loss_r, x, widen(rdx.read()));
  EXPECT_LT(cr.max_rel_error, 1e-4);
  std::printf("split / repeat backward: finite-difference max rel error %.2e, %.2e, %.2e\n",
              ca.max_rel_error, cb.max_rel_error, cr.max_rel_error);
}

TEST(Concat, RejectsMismatchedShapes) {
  Placed a(device(), std::vector<float>(12), {2, 3, 2}),
      b(device(), std::vector<float>(8), {2, 2, 2}), c(device(), std::vector<float>(12), {2, 2, 3}),
      y(device(), std::vector<float>(24), {2, 6, 2});
  Recording rec(device());
  EXPECT_THROW(record_concat(rec, {a.tensor(), b.tensor()}, y.tensor()), std::invalid_argument);
  EXPECT_THROW(record_concat(rec, {a.tensor(), c.tensor()}, y.tensor()), std::invalid_argument);
  EXPECT_THROW(record_split(rec, y.tensor(), {}), std::invalid_argument);
  EXPECT_THROW(record_repeat_time(rec, a.tensor(), y.tensor()), std::invalid_argument);
  EXPECT_THROW(record_repeat_time_backward(rec, a.tensor(), b.tensor()), std::invalid_argument);
}

}  // namespace
}  // namespace vkg::nn
