#include "runtime/recorder.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "nn/ops/eltwise.h"
#include "nn/ops/loss.h"
#include "runtime/fill.h"
#include "runtime/gemm.h"
#include "tests/common/test_device.h"

namespace vkg {
namespace {

using nn::Tensor;
using testing_support::device;

TEST(Recorder, DependentChainGetsBarriersAndTheRightResult) {
  Device& d = device();
  Buffer x(d, 64 * 4), y(d, 64 * 4), z(d, 64 * 4);
  Recording rec(d);
  record_fill(rec, x, 2.0f, 0, 64);                                    // write x
  nn::record_leaky_relu(rec, Tensor(x, {64}), Tensor(y, {64}), 0.2f);  // read x (RAW)
  record_fill(rec, x, -3.0f, 0, 64);                                   // write x again (WAR)
  nn::record_leaky_relu(rec, Tensor(x, {64}), Tensor(z, {64}), 0.2f);  // read x (RAW)
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 3u);
  for (float v : y.download<float>()) ASSERT_EQ(v, 2.0f);
  for (float v : z.download<float>()) ASSERT_FLOAT_EQ(v, -0.6f);
}

TEST(Recorder, WriteAfterWriteGetsABarrier) {
  Device& d = device();
  Buffer x(d, 16 * 4);
  Recording rec(d);
  record_fill(rec, x, 1.0f, 0, 16);
  record_fill(rec, x, 5.0f, 0, 16);
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 1u);
  for (float v : x.download<float>()) ASSERT_EQ(v, 5.0f);
}

TEST(Recorder, ReadOnlyPairAndDisjointWritesNeedNoBarrier) {
  Device& d = device();
  std::vector<float> values(32, -1.0f);
  Buffer x = Buffer::of<float>(d, values), out(d, 64 * 4);
  Recording rec(d);
  // Both read x; they write the two halves of one buffer.
  nn::record_leaky_relu(rec, Tensor(x, {32}), Tensor(out, {32}, 0), 0.5f);
  nn::record_leaky_relu(rec, Tensor(x, {32}), Tensor(out, {32}, 32), 0.25f);
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 0u);
  std::vector<float> got = out.download<float>();
  EXPECT_EQ(got[0], -0.5f);
  EXPECT_EQ(got[63], -0.25f);
}

TEST(Recorder, CopiesAndFillsAreTracked) {
  Device& d = device();
  Buffer a(d, 256), b(d, 256);
  Recording rec(d);
  rec.fill(a, 0x40400000);  // 3.0f
  rec.copy(a, b, 128, 0, 128);
  rec.fill(a, 0);  // write after the copy's read
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 2u);
  std::vector<float> got = b.download<float>();
  EXPECT_EQ(got[32], 3.0f);
  EXPECT_EQ(got[63], 3.0f);
  for (float v : a.download<float>()) ASSERT_EQ(v, 0.0f);
}

// Mixed chains of dispatches, copies and fills: each is a case where a barrier that blocked
// only the next command's stages left a later command of the other kind unordered against an
// earlier write. The values are right on an in-order device either way; what fails is
// synchronization validation (VKG_VALIDATION=1), which counts the hazard as an error.
class MixedChain : public ::testing::Test {
 protected:
  void SetUp() override { errors_before_ = device().validation_errors(); }
  void TearDown() override {
    EXPECT_EQ(device().validation_errors(), errors_before_)
        << "validation (with synchronization checks when VKG_VALIDATION=1) reported a hazard";
  }

 private:
  size_t errors_before_ = 0;
};

TEST_F(MixedChain, DispatchWriteThenDispatchReadThenCopyRead) {
  Device& d = device();
  Buffer x(d, 64 * 4), y(d, 64 * 4), z(d, 64 * 4);
  Recording rec(d);
  record_fill(rec, x, -2.0f, 0, 64);                                   // compute writes x
  nn::record_leaky_relu(rec, Tensor(x, {64}), Tensor(y, {64}), 0.5f);  // compute reads x
  rec.copy(x, z, 64 * 4);                                              // transfer reads x
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 1u);  // the one barrier must also hold the copy back
  for (float v : y.download<float>()) ASSERT_EQ(v, -1.0f);
  for (float v : z.download<float>()) ASSERT_EQ(v, -2.0f);
}

TEST_F(MixedChain, FillBetweenDispatches) {
  Device& d = device();
  std::vector<float> ones(64, 1.0f);
  Buffer a = Buffer::of<float>(d, ones), x(d, 64 * 4), z(d, 64 * 4);
  Recording rec(d);
  nn::record_leaky_relu(rec, Tensor(a, {64}), Tensor(x, {64}), 0.5f);  // reads a, writes x
  rec.fill(a, 0);  // zeroes a (after the read): the barrier before it is compute -> all
  nn::record_leaky_relu(rec, Tensor(x, {64}), Tensor(z, {64}), 0.5f);  // reads x
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 1u);
  for (float v : z.download<float>()) ASSERT_EQ(v, 1.0f);
  for (float v : a.download<float>()) ASSERT_EQ(v, 0.0f);
}

TEST_F(MixedChain, CopyThenDispatchThenCopy) {
  Device& d = device();
  std::vector<float> values(64, -4.0f);
  Buffer src = Buffer::of<float>(d, values), x(d, 64 * 4), y(d, 64 * 4), out(d, 64 * 4);
  Recording rec(d);
  rec.copy(src, x, 64 * 4);                                             // transfer writes x
  nn::record_leaky_relu(rec, Tensor(x, {64}), Tensor(y, {64}), 0.25f);  // compute reads x
  rec.copy(x, out, 64 * 4);                                             // transfer reads x
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 1u);
  for (float v : y.download<float>()) ASSERT_EQ(v, -1.0f);
  for (float v : out.download<float>()) ASSERT_EQ(v, -4.0f);
}

TEST_F(MixedChain, LossGradientThenHostCopyThenBackward) {
  // A training step's shape: the loss writes its value and the gradient; the value is
  // copied to a host buffer for logging; a backward kernel then reads the gradient.
  Device& d = device();
  const uint32_t n = 32;
  std::vector<float> pred(n), target(n, 0.0f), x(n, 1.0f);
  for (uint32_t i = 0; i < n; ++i) pred[i] = (i % 2) ? 1.0f : -1.0f;
  Buffer gpred = Buffer::of<float>(d, pred), gtarget = Buffer::of<float>(d, target),
         gx = Buffer::of<float>(d, x), value(d, 4), grad(d, n * 4), dx(d, n * 4),
         logged(d, 4, MemoryUse::Host);
  Recording rec(d);
  rec.fill(grad, 0);
  nn::record_l1_loss(rec, Tensor(gpred, {n}), Tensor(gtarget, {n}), Tensor(value, {1}),
                     Tensor(grad, {n}));
  rec.copy(value, logged, 4);
  nn::record_leaky_relu_backward(rec, Tensor(gx, {n}), Tensor(grad, {n}), Tensor(dx, {n}), 0.2f);
  rec.submit();
  EXPECT_EQ(rec.barrier_count(), 2u);  // fill -> loss, loss -> copy (which must cover dx too)
  EXPECT_FLOAT_EQ(logged.download<float>()[0], 1.0f);
  std::vector<float> got = dx.download<float>();
  for (uint32_t i = 0; i < n; ++i) ASSERT_FLOAT_EQ(got[i], pred[i] / float(n)) << i;
}

TEST(Recorder, ScratchBuffersLiveWithTheRecordingAndAreTracked) {
  Device& d = device();
  Buffer out(d, 64);
  Recording rec(d);
  const Buffer& scratch = rec.scratch(64);
  EXPECT_EQ(scratch.size(), 64u);
  EXPECT_NE(&rec.scratch(64), &scratch);  // each call gets its own buffer
  rec.fill(scratch, 0x40400000);          // 3.0f
  rec.copy(scratch, out, 64);             // read after write
  rec.submit();
  rec.submit();  // replays with the same scratch
  EXPECT_EQ(rec.barrier_count(), 1u);
  for (float v : out.download<float>()) ASSERT_EQ(v, 3.0f);
}

TEST(Recorder, ReplayingOneRecordingEqualsSeparateSubmits) {
  Device& d = device();
  const uint32_t n = 1000;
  std::vector<float> x(n), dy(n);
  for (uint32_t i = 0; i < n; ++i) {
    x[i] = (i % 3 == 0) ? -1.0f : 1.0f;
    dy[i] = 0.001f * float(i % 17) - 0.004f;
  }
  Buffer gx = Buffer::of<float>(d, x), gdy = Buffer::of<float>(d, dy);
  std::vector<float> zeros(n, 0.0f);
  Buffer replayed = Buffer::of<float>(d, zeros), separate = Buffer::of<float>(d, zeros);

  Recording once(d);
  nn::record_leaky_relu_backward(once, Tensor(gx, {n}), Tensor(gdy, {n}), Tensor(replayed, {n}),
                                 0.2f, true);
  for (int i = 0; i < 100; ++i) once.submit();
  for (int i = 0; i < 100; ++i) {
    Recording each(d);
    nn::record_leaky_relu_backward(each, Tensor(gx, {n}), Tensor(gdy, {n}), Tensor(separate, {n}),
                                   0.2f, true);
    each.submit();
  }
  std::vector<float> a = replayed.download<float>(), b = separate.download<float>();
  EXPECT_EQ(a, b);
  EXPECT_NEAR(a[1], 100 * dy[1], 1e-5);
  EXPECT_NEAR(a[0], 100 * 0.2f * dy[0], 1e-5);
}

TEST(Recorder, StartReturnsATicketAndTheHostWorksWhileTheGpuRuns) {
  Device& d = device();
  const uint32_t n = 512;
  Buffer a(d, n * n * 4), b(d, n * n * 4), c(d, n * n * 4);
  Recording gemm(d);
  gemm.fill(a, 0x3f800000);  // 1.0f
  gemm.fill(b, 0x40000000);  // 2.0f
  record_gemm(gemm, {n, n, n}, a, b, c);
  gemm.submit();  // builds the pipelines, so the next start() only submits

  Ticket ticket = gemm.start();
  // A recording runs once at a time: a second start before the first finished is refused
  // unless the GPU already finished it (a 268 MFLOP GEMM outlasts one host call here).
  if (!ticket.done()) {
    EXPECT_THROW((void)gemm.start(), std::runtime_error);
  }
  std::vector<float> next_batch(n, 3.0f);  // host work overlapping the GPU's
  Buffer staged = Buffer::of<float>(d, next_batch);
  ticket.wait();
  EXPECT_TRUE(ticket.done());
  ticket.wait();  // waiting again returns at once
  std::vector<float> got = c.download<float>();
  EXPECT_EQ(got.front(), 2.0f * n);
  EXPECT_EQ(got.back(), 2.0f * n);
  gemm.start().wait();  // replayable after the wait
}

TEST(Recorder, TwoRecordingsDoubleBufferTheInput) {
  // Step t runs from slot t % 2 while the host writes batch t + 1 into the other slot.
  Device& d = device();
  const uint32_t n = 256;
  Buffer slot[2] = {Buffer(d, n * 4), Buffer(d, n * 4)},
         out[2] = {Buffer(d, n * 4), Buffer(d, n * 4)};
  Recording step0(d), step1(d);
  Recording* steps[2] = {&step0, &step1};
  for (int s = 0; s < 2; ++s)
    nn::record_leaky_relu(*steps[s], Tensor(slot[s], {n}), Tensor(out[s], {n}), 0.5f);
  auto batch = [&](int t) { return std::vector<float>(n, -float(t + 1)); };
  slot[0].upload<float>(batch(0));
  Ticket running = step0.start();
  for (int t = 1; t <= 4; ++t) {
    slot[t % 2].upload<float>(batch(t));  // the other slot, while step t - 1 runs
    running.wait();
    EXPECT_EQ(out[(t - 1) % 2].download<float>()[7], -0.5f * float(t)) << "step " << t - 1;
    running = steps[t % 2]->start();
  }
  running.wait();
  EXPECT_EQ(out[0].download<float>()[0], -0.5f * 5.0f);
}

TEST_F(MixedChain, RecordedUploadAndDownloadFollowEachReplay) {
  Device& d = device();
  const uint32_t n = 64;
  Buffer x(d, n * 4), y(d, n * 4);
  Recording rec(d);
  std::span<std::byte> input = rec.upload(x);
  ASSERT_EQ(input.size(), n * 4u);
  nn::record_leaky_relu(rec, Tensor(x, {n}), Tensor(y, {n}), 0.5f);
  const Buffer& result = rec.download(y, 4 * 4, 8 * 4);  // elements 4..11
  ASSERT_EQ(result.size(), 8 * 4u);
  EXPECT_EQ(rec.barrier_count(), 2u);  // upload copy -> dispatch -> download copy
  for (float value : {-2.0f, 6.0f}) {
    std::vector<float> batch(n, value);
    batch[5] = -10.0f;
    std::memcpy(input.data(), batch.data(), input.size());
    rec.start().wait();
    std::vector<float> got = result.download<float>();
    EXPECT_EQ(got[0], value < 0 ? 0.5f * value : value);
    EXPECT_EQ(got[1], -5.0f);
  }
  EXPECT_THROW(rec.upload(x, 0, 8), std::logic_error);  // no commands after the first start
  EXPECT_THROW(Recording(d).download(y, n * 4 + 4), std::out_of_range);
}

TEST(Recorder, AddingAfterSubmitIsRefused) {
  Device& d = device();
  Buffer x(d, 64);
  Recording rec(d);
  rec.fill(x, 0);
  rec.submit();
  EXPECT_THROW(rec.fill(x, 1), std::logic_error);
}

TEST(Recorder, ProfilingGivesOneTimingPerCommand) {
  Device& d = device();
  if (!d.info().timestamps) GTEST_SKIP() << "device has no timestamps";
  Buffer a(d, 128 * 128 * 4), b(d, 128 * 128 * 4), c(d, 128 * 128 * 4);
  Recording rec(d, true);
  rec.fill(a, 0);
  rec.fill(b, 0);
  record_gemm(rec, {128, 128, 128}, a, b, c, "gemm 128");
  rec.submit();
  auto timings = rec.timings();
  ASSERT_EQ(timings.size(), 3u);
  EXPECT_EQ(timings[2].label, "gemm 128");
  for (const auto& t : timings) EXPECT_GE(t.milliseconds, 0.0);
}

TEST(Recorder, MismatchedBindingsAndPushSizesAreClearErrors) {
  Device& d = device();
  Buffer x(d, 64);
  const Pipeline& fill = d.pipelines().get({"fill.comp", {Binding::Write}, {}, 12});
  Recording rec(d);
  struct {
    uint32_t a, b;
    float c;
  } push{0, 1, 0};
  EXPECT_THROW(rec.dispatch(fill, {x, x}, {1}, push), std::invalid_argument);
  EXPECT_THROW(rec.dispatch(fill, {x}, {1}, uint32_t(0)), std::invalid_argument);
}

TEST(Recorder, AHangIsReportedNotWaitedForever) {
  Device& d = device();
  const uint32_t n = 1024;
  Buffer a(d, n * n * 4), b(d, n * n * 4), c(d, n * n * 4);
  Recording rec(d);
  rec.fill(a, 0);
  rec.fill(b, 0);
  record_gemm(rec, {n, n, n}, a, b, c);
  setenv("VKG_GPU_TIMEOUT", "0.000001", 1);
  try {
    rec.submit();
    ADD_FAILURE() << "a 2 GFLOP GEMM finished within 1 us";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("did not finish"), std::string::npos) << e.what();
  }
  unsetenv("VKG_GPU_TIMEOUT");
  EXPECT_THROW(rec.submit(), std::runtime_error);  // still in flight
}

}  // namespace
}  // namespace vkg
