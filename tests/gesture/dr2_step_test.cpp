// The full DR² step on a narrow generator: the losses it reports against a separate forward
// pass on the same parameters, the discriminator's gradient free of the generator's pass
// through it (frozen), and the adversarial gradient reaching the generator.
#include "gesture/dr2_step.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conformance/conformance.h"
#include "nn/ops/loss.h"
#include "tests/common/test_device.h"

namespace vkg::gesture {
namespace {

using conformance::random_floats;
using testing_support::device;

constexpr uint32_t kBatch = 2;

struct Problem {
  Audio2GesturesConfig config{.width = 16};
  nn::ParameterStore g_store, d_store;
  Audio2Gestures generator{g_store, config};
  PatchDiscriminator discriminator{d_store, config.outputs()};
  std::vector<float> features = random_floats(kBatch * 128 * 29, 1, -2.0f, 2.0f);
  std::vector<float> pose_x = random_floats(kBatch * 59, 2), pose_y = random_floats(kBatch * 59, 3);
  std::vector<float> target = random_floats(kBatch * 69 * 128, 4, -2.0f, 2.0f);
  std::vector<float> real = random_floats(kBatch * 69 * 128, 5, -2.0f, 2.0f);
  Problem() {
    g_store.allocate(device(), 6);
    d_store.allocate(device(), 7);
  }
  Dr2Batch batch() const { return {features, pose_x, target, pose_y, real}; }
};

// Splits N x 69 x T into its face, body and hands parts.
std::vector<float> part(const std::vector<float>& all, uint32_t from, uint32_t count) {
  std::vector<float> out;
  for (uint32_t n = 0; n < kBatch; ++n)
    out.insert(out.end(), all.begin() + (size_t(n) * 69 + from) * 128,
               all.begin() + (size_t(n) * 69 + from + count) * 128);
  return out;
}

double mean_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += std::abs(double(a[i]) - b[i]);
  return s / double(a.size());
}

TEST(Dr2Step, ReportsTheLossesOfItsForwardPass) {
  Problem s;
  // The generator's outputs on the step's parameters (training-mode BatchNorm, as the step).
  Recording rec(device());
  nn::Graph g(rec, nn::Pass::Train);
  nn::Value f = g.input({kBatch, 128, 29}), px = g.input({kBatch, 59});
  auto x = s.generator(g, f, px);
  g.upload(f.tensor, s.features);
  g.upload(px.tensor, s.pose_x);
  rec.submit();
  std::vector<float> face = g.download(x.face.tensor), body = g.download(x.body.tensor),
                     hands = g.download(x.hands.tensor);

  Dr2Step step(device(), s.generator, s.g_store, &s.discriminator, &s.d_store, kBatch, {});
  Dr2Losses l = step.run(s.batch());
  EXPECT_NEAR(l.face, mean_abs_difference(face, part(s.target, 0, 10)), 1e-5);
  EXPECT_NEAR(l.body, mean_abs_difference(body, part(s.target, 10, 35)), 1e-5);
  EXPECT_NEAR(l.hands, mean_abs_difference(hands, part(s.target, 45, 24)), 1e-5);
  double first = 0;  // |pose part at frame 0 - noised initial pose|
  for (uint32_t n = 0; n < kBatch; ++n)
    for (uint32_t c = 0; c < 59; ++c) {
      float out =
          c < 35 ? body[(size_t(n) * 35 + c) * 128] : hands[(size_t(n) * 24 + c - 35) * 128];
      first += std::abs(double(out) - s.pose_x[size_t(n) * 59 + c]);
    }
  EXPECT_NEAR(l.first_x, first / (kBatch * 59), 1e-5);
  EXPECT_GT(l.first_y, 0);
  EXPECT_GT(l.velocity, 0);
  EXPECT_GT(l.gan_generator, 0);
  EXPECT_GT(l.gan_discriminator, 0);
}

// The discriminator's gradient from its own loss alone, on the generator's unpaired output.
std::vector<float> discriminator_only_grads(Problem& s) {
  Recording rec(device());
  nn::Graph g(rec, nn::Pass::Train);
  g.zero_grads(s.d_store);
  nn::Value f = g.input({kBatch, 128, 29}), py = g.input({kBatch, 59});
  nn::Value real = g.input({kBatch, 69, 128});
  std::vector<nn::Value> parts;
  {
    auto y = s.generator(g, f, py);
    parts = {y.face, y.body, y.hands};
  }
  nn::Value fake{nn::concat(g, parts).tensor};
  nn::Value sr = s.discriminator(g, real), sf = s.discriminator(g, fake);
  nn::Tensor value = g.scratch({1});
  nn::record_lsgan_discriminator_loss(rec, sr.tensor, sf.tensor, value, g.grad_for_adding(sr),
                                      g.grad_for_adding(sf));
  g.backward();
  g.upload(f.tensor, s.features);
  g.upload(py.tensor, s.pose_y);
  g.upload(real.tensor, s.real);
  rec.submit();
  return s.d_store.download_grads();
}

TEST(Dr2Step, TheFrozenDiscriminatorTakesOnlyItsOwnGradient) {
  Problem s;
  std::vector<float> d_before = s.d_store.download();
  // Running statistics move on every forward: compare gradients on the same starting point.
  std::vector<float> want = discriminator_only_grads(s);
  s.d_store.upload(d_before);
  Dr2Step step(device(), s.generator, s.g_store, &s.discriminator, &s.d_store, kBatch, {});
  step.run(s.batch());
  std::vector<float> got = s.d_store.download_grads();
  double worst = 0, scale = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    worst = std::max(worst, double(std::abs(got[i] - want[i])));
    scale = std::max(scale, double(std::abs(want[i])));
  }
  EXPECT_GT(scale, 0);
  EXPECT_LT(worst, 1e-5 * scale);
}

TEST(Dr2Step, TheAdversarialTermReachesTheGenerator) {
  std::vector<float> with_gan, without;
  for (double w : {0.1, 0.0}) {
    Problem s;
    Dr2Options options;
    options.w_gan = w;
    Dr2Step step(device(), s.generator, s.g_store, &s.discriminator, &s.d_store, kBatch, options);
    step.run(s.batch());
    (w > 0 ? with_gan : without) = s.g_store.download_grads();
  }
  double differ = 0, scale = 0;
  for (size_t i = 0; i < with_gan.size(); ++i) {
    differ = std::max(differ, double(std::abs(with_gan[i] - without[i])));
    scale = std::max(scale, double(std::abs(without[i])));
  }
  EXPECT_GT(differ, 1e-4 * scale) << "the GAN loss changed no generator gradient";
  EXPECT_LT(differ, scale) << "weight 0.1 should not swamp the reconstruction terms";
}

// The step encodes the audio once for both branches. The same step with two whole generator
// passes, as docs/design.md writes it: the same generator gradients, and the same running
// statistics (two momentum updates).
TEST(Dr2Step, OneSharedAudioEncodingEqualsTwoGeneratorPasses) {
  Problem s;
  Dr2Options options;
  options.gan = false;
  std::vector<float> start = s.g_store.download();

  Recording rec(device());
  nn::Graph g(rec, nn::Pass::Train);
  g.zero_grads(s.g_store);
  nn::Value f = g.input({kBatch, 128, 29}), px = g.input({kBatch, 59}), py = g.input({kBatch, 59});
  nn::Value face = g.input({kBatch, 10, 128}), body = g.input({kBatch, 35, 128}),
            hands = g.input({kBatch, 24, 128});
  auto x = s.generator(g, f, px);
  auto y = s.generator(g, f, py);
  nn::Tensor loss = g.scratch({1});
  nn::record_l1_loss(rec, x.face.tensor, face.tensor, loss, g.grad_for_adding(x.face), 1.0f);
  nn::record_l1_loss(rec, x.body.tensor, body.tensor, loss, g.grad_for_adding(x.body), 1.0f);
  nn::record_l1_loss(rec, x.hands.tensor, hands.tensor, loss, g.grad_for_adding(x.hands), 1.0f);
  nn::Value all_x = nn::concat(g, {x.face, x.body, x.hands});
  nn::Value target_x = nn::concat(g, {face, body, hands});
  nn::record_velocity_l1_loss(rec, all_x.tensor, target_x.tensor, loss, g.grad_for_adding(all_x),
                              float(options.w_velocity));
  nn::Value pose_x = nn::concat(g, {x.body, x.hands}), pose_y = nn::concat(g, {y.body, y.hands});
  nn::record_first_frame_l1_loss(rec, pose_x.tensor, px.tensor, loss, g.grad_for_adding(pose_x),
                                 float(options.w_first));
  nn::record_first_frame_l1_loss(rec, pose_y.tensor, py.tensor, loss, g.grad_for_adding(pose_y),
                                 float(options.w_first));
  g.backward();
  g.upload(f.tensor, s.features);
  g.upload(px.tensor, s.pose_x);
  g.upload(py.tensor, s.pose_y);
  g.upload(face.tensor, part(s.target, 0, 10));
  g.upload(body.tensor, part(s.target, 10, 35));
  g.upload(hands.tensor, part(s.target, 45, 24));
  rec.submit();
  std::vector<float> want_grads = s.g_store.download_grads(), want = s.g_store.download();

  s.g_store.upload(start);
  Dr2Step step(device(), s.generator, s.g_store, nullptr, nullptr, kBatch, options);
  step.run(s.batch());
  std::vector<float> got_grads = s.g_store.download_grads(), got = s.g_store.download();
  double worst = 0, scale = 0;
  for (size_t i = 0; i < want_grads.size(); ++i) {
    worst = std::max(worst, double(std::abs(got_grads[i] - want_grads[i])));
    scale = std::max(scale, double(std::abs(want_grads[i])));
  }
  EXPECT_GT(scale, 0);
  EXPECT_LT(worst, 1e-5 * scale);
  size_t stats = 0;
  for (const auto& info : s.g_store.registry().all()) {
    if (info.role != nn::Role::RunningStat) continue;
    for (uint64_t i = 0; i < info.numel(); ++i) {
      float w = want[info.offset + i], v = got[info.offset + i];
      EXPECT_NEAR(v, w, 1e-6 * (1 + std::abs(w))) << info.name << "[" << i << "]";
      ++stats;
    }
  }
  EXPECT_GT(stats, 0u);
}

TEST(Dr2Step, WithoutTheGanThereIsNoDiscriminatorStep) {
  Problem s;
  Dr2Options options;
  options.gan = false;
  std::vector<float> d_before = s.d_store.download();
  Dr2Step step(device(), s.generator, s.g_store, nullptr, nullptr, kBatch, options);
  std::vector<float> g_before = s.g_store.download();
  Dr2Losses l = step.run(s.batch());
  EXPECT_EQ(l.gan_generator, 0);
  EXPECT_NE(s.g_store.download(), g_before);
  EXPECT_EQ(s.d_store.download(), d_before);
  EXPECT_EQ(step.discriminator_optimizer(), nullptr);
}

}  // namespace
}  // namespace vkg::gesture
