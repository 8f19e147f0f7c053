// The generator against docs/design.md's network table: parameter names, shapes and count, and
// every block's output shape on the device.
#include "gesture/audio2gestures.h"

#include <gtest/gtest.h>

#include "conformance/conformance.h"
#include "tests/common/test_device.h"

namespace vkg::gesture {
namespace {

using testing_support::device;
using Shape = std::vector<uint32_t>;

TEST(Audio2Gestures, ParametersAreTheTablesWithPyTorchNamesAndShapes) {
  nn::ParameterStore store;
  Audio2Gestures net(store);
  nn::ParameterRegistry& r = store.registry();
  r.seal();
  // Conv/linear weights and biases plus BatchNorm weights and biases, as
  // sum(p.numel() for p in module.parameters()) counts them.
  EXPECT_EQ(r.trainable_count(), 5'014'981u);
  EXPECT_EQ(r.batch_counters().size(), 12u) << "4 audio blocks + 8 U-Net levels";
  const std::pair<const char*, Shape> expected[] = {
      {"audio.c1.conv.weight", {32, 1, 4, 4}},
      {"audio.c1.bn.running_var", {32}},
      {"audio.c3.conv.weight", {256, 128, 4, 4}},
      {"audio.c4.conv.weight", {256, 256, 3, 1}},
      {"audio.unet.down.3.conv.weight", {256, 256, 4}},
      {"audio.unet.up.0.conv.weight", {256, 256, 4}},
      {"audio.unet.up.2.conv.weight", {512, 256, 4}},
      {"audio.unet.up.3.bn.bias", {256}},
      {"pose.l1.weight", {128, 59}},
      {"pose.l2.bias", {128}},
      {"pose.l3.weight", {32, 128}},
      {"face.c1.weight", {256, 288, 3}},
      {"body.c3.weight", {35, 256, 3}},
      {"hand.c3.weight", {24, 256, 3}},
      {"hand.c3.bias", {24}},
  };
  for (const auto& [name, shape] : expected) EXPECT_EQ(r.at(name).shape, shape) << name;
  // state_dict order: the audio encoder first, the hand decoder last.
  EXPECT_EQ(r.all().front().name, "audio.c1.conv.weight");
  EXPECT_EQ(r.all().back().name, "hand.c3.bias");
}

TEST(Audio2Gestures, TranslationWidensTheBodyDecoderAndThePose) {
  nn::ParameterStore store;
  Audio2GesturesConfig config;
  config.translation = true;
  Audio2Gestures net(store, config);
  nn::ParameterRegistry& r = store.registry();
  r.seal();
  EXPECT_EQ(r.at("body.c3.weight").shape, (Shape{38, 256, 3}));
  EXPECT_EQ(r.at("pose.l1.weight").shape, (Shape{128, 62}));
  // 3 more outputs of Conv1d(256, ., 3) with bias, 3 more inputs of Linear(., 128).
  EXPECT_EQ(r.trainable_count(), 5'014'981u + 3 * (256 * 3 + 1) + 3 * 128);
}

TEST(Audio2Gestures, EveryBlockHasTheTablesShape) {
  nn::ParameterStore store;
  Audio2Gestures net(store);
  store.allocate(device(), 1);
  Recording rec(device());
  nn::Graph g(rec, nn::Pass::Eval);
  const uint32_t n = 2;
  nn::Value features = g.input({n, 128, 29}), pose = g.input({n, 59});
  Audio2Gestures::Trace t;
  Audio2Gestures::Output out = net.forward_traced(g, features, pose, &t);
  EXPECT_EQ(t.c1.shape(), (Shape{n, 32, 64, 13}));
  EXPECT_EQ(t.c2.shape(), (Shape{n, 128, 32, 5}));
  EXPECT_EQ(t.c3.shape(), (Shape{n, 256, 32, 2}));
  EXPECT_EQ(t.c4.shape(), (Shape{n, 256, 32, 2}));
  EXPECT_EQ(t.reshaped.shape(), (Shape{n, 256, 64}));
  EXPECT_EQ(t.interpolated.shape(), (Shape{n, 256, 128}));
  EXPECT_EQ(t.unet.shape(), (Shape{n, 256, 128}));
  EXPECT_EQ(t.pose.shape(), (Shape{n, 32}));
  EXPECT_EQ(t.joined.shape(), (Shape{n, 288, 128}));
  EXPECT_EQ(out.face.shape(), (Shape{n, 10, 128}));
  EXPECT_EQ(out.body.shape(), (Shape{n, 35, 128}));
  EXPECT_EQ(out.hands.shape(), (Shape{n, 24, 128}));
}

TEST(Audio2Gestures, DecodersWriteIntoTheOutputLayoutOfAWindow) {
  // One window in an eval graph (what generation decodes): the three decoders write face, body
  // and hands into one laid-out tensor, which joining them copies nothing into, and which holds
  // what concatenating them gives.
  nn::ParameterStore store;
  Audio2Gestures net(store, {.width = 16});
  store.allocate(device(), 3);
  Recording rec(device());
  nn::Graph g(rec, nn::Pass::Eval);
  nn::Value audio = g.input({1, 16, 128}), pose = g.input({1, 59});
  nn::ChannelJoin output = net.output_layout(g, 1);
  Audio2Gestures::Output o = net.decode(g, net.decoder_input(g, 1), audio, pose, &output);
  const size_t before = rec.dispatch_count();
  nn::Value joined = output.join(g, {o.face, o.body, o.hands});
  EXPECT_EQ(rec.dispatch_count(), before) << "the decoders wrote their parts in place";
  EXPECT_EQ(joined.shape(), (Shape{1, 69, 128}));
  nn::Value copied = nn::concat(g, {o.face, o.body, o.hands});
  g.upload(audio.tensor, conformance::random_floats(16 * 128, 1));
  g.upload(pose.tensor, conformance::random_floats(59, 2));
  rec.submit();
  EXPECT_EQ(g.download(joined.tensor), g.download(copied.tensor));
}

}  // namespace
}  // namespace vkg::gesture
