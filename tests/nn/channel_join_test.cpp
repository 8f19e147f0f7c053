// ChannelJoin: a concatenation laid out before its parts are made. In an eval graph at batch 1
// the ops making the parts write into it and the join copies nothing; elsewhere it is concat().
#include <gtest/gtest.h>

#include "conformance/conformance.h"
#include "nn/layers.h"
#include "tests/common/test_device.h"

namespace vkg::nn {
namespace {

using conformance::random_floats;
using testing_support::device;
using Shape = std::vector<uint32_t>;

// cat(a, b, dim=1) of N x C_a x T and N x C_b x T, on the host.
std::vector<float> cat(const std::vector<float>& a, const std::vector<float>& b, uint32_t n) {
  const size_t ra = a.size() / n, rb = b.size() / n;
  std::vector<float> y;
  for (uint32_t i = 0; i < n; ++i) {
    y.insert(y.end(), a.begin() + i * ra, a.begin() + (i + 1) * ra);
    y.insert(y.end(), b.begin() + i * rb, b.begin() + (i + 1) * rb);
  }
  return y;
}

TEST(ChannelJoin, PartsWrittenInPlaceAtBatchOneNeedNoCopy) {
  Recording rec(device());
  Graph g(rec, Pass::Eval);
  ChannelJoin join(g, {{1, 2, 5}, {1, 3, 5}});
  ASSERT_NE(join.part(0), nullptr);
  ASSERT_NE(join.part(1), nullptr);
  EXPECT_EQ(join.part(0)->shape(), (Shape{1, 2, 5}));
  EXPECT_EQ(join.part(1)->shape(), (Shape{1, 3, 5}));

  Value x = g.input({1, 2}), z = g.input({1, 3});
  Value a = repeat_time(g, x, 5, join.part(0)), b = repeat_time(g, z, 5, join.part(1));
  const size_t before = rec.dispatch_count();
  Value y = join.join(g, {a, b});
  EXPECT_EQ(rec.dispatch_count(), before) << "both parts are in place: nothing to copy";
  EXPECT_EQ(y.shape(), (Shape{1, 5, 5}));
  g.upload(x.tensor, std::vector<float>{1, 2});
  g.upload(z.tensor, std::vector<float>{3, 4, 5});
  rec.submit();
  std::vector<float> want;
  for (float v : {1, 2, 3, 4, 5}) want.insert(want.end(), 5, v);
  EXPECT_EQ(g.download(y.tensor), want);
}

TEST(ChannelJoin, APartMadeElsewhereIsCopiedIn) {
  Recording rec(device());
  Graph g(rec, Pass::Eval);
  ChannelJoin join(g, {{1, 2, 3}, {1, 1, 3}});
  Value a = g.input({1, 2, 3});  // not the join's part: the join copies it
  Value z = g.input({1, 1});
  Value b = repeat_time(g, z, 3, join.part(1));
  const size_t before = rec.dispatch_count();
  Value y = join.join(g, {a, b});
  EXPECT_EQ(rec.dispatch_count(), before + 1);
  g.upload(a.tensor, std::vector<float>{1, 2, 3, 4, 5, 6});
  g.upload(z.tensor, std::vector<float>{7});
  rec.submit();
  EXPECT_EQ(g.download(y.tensor), (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 7, 7}));
}

TEST(ChannelJoin, ALayerWritesItsOutputIntoAPart) {
  // A convolution's output given as the join's second part equals the same convolution
  // concatenated after the fact.
  ParameterStore store;
  Conv1dParams same;
  same.pad_left = same.pad_right = 1;
  Conv1d conv(store, "conv", 3, 4, 3, same);
  store.allocate(device(), 7);
  auto first = random_floats(2 * 8, 1), input = random_floats(3 * 8, 2);

  Recording rec(device());
  Graph g(rec, Pass::Eval);
  Value a = g.input({1, 2, 8}), x = g.input({1, 3, 8});
  EXPECT_EQ(conv.output_shape(x), (Shape{1, 4, 8}));
  ChannelJoin join(g, {{1, 2, 8}, {1, 4, 8}});
  Value in_place = join.join(g, {a, conv(g, x, join.part(1))});
  Value separate = concat(g, {a, conv(g, x)});
  g.upload(a.tensor, first);
  g.upload(x.tensor, input);
  rec.submit();
  EXPECT_EQ(g.download(in_place.tensor), g.download(separate.tensor));
}

TEST(ChannelJoin, TrainingAndBatchesOfSeveralJoinByCopying) {
  for (auto [pass, n] : {std::pair{Pass::Train, 1u}, std::pair{Pass::BatchStatistics, 1u},
                         std::pair{Pass::Eval, 2u}}) {
    SCOPED_TRACE("pass " + std::to_string(int(pass)) + ", batch " + std::to_string(n));
    Recording rec(device());
    Graph g(rec, pass);
    ChannelJoin join(g, {{n, 1, 4}, {n, 2, 4}});
    EXPECT_EQ(join.part(0), nullptr);
    EXPECT_EQ(join.part(1), nullptr);
    Value a = g.input({n, 1, 4}), b = g.input({n, 2, 4});
    Value y = join.join(g, {a, b});
    auto av = random_floats(n * 4, 3), bv = random_floats(n * 8, 4);
    g.upload(a.tensor, av);
    g.upload(b.tensor, bv);
    rec.submit();
    EXPECT_EQ(g.download(y.tensor), cat(av, bv, n));
  }
}

TEST(ChannelJoin, RefusesMismatchedPartsAndDestinationsOutsideAnEvalGraph) {
  Recording rec(device());
  Graph eval(rec, Pass::Eval);
  EXPECT_THROW(ChannelJoin(eval, {}), std::invalid_argument);
  EXPECT_THROW(ChannelJoin(eval, {{1, 2, 4}, {1, 2, 5}}), std::invalid_argument);
  ChannelJoin join(eval, {{1, 2, 4}, {1, 3, 4}});
  Value two = eval.input({1, 2, 4}), other = eval.input({1, 2, 4});
  EXPECT_THROW(join.join(eval, {two, other}), std::invalid_argument) << "part 1 is 3 x 4";
  EXPECT_THROW(join.join(eval, {two}), std::invalid_argument);
  // A destination of the wrong shape.
  EXPECT_THROW(repeat_time(eval, eval.input({1, 2}), 5, join.part(0)), std::invalid_argument);

  Recording training(device());
  Graph train(training, Pass::Train);
  Value x = train.input({1, 2}), dest = train.input({1, 2, 4});
  EXPECT_THROW(repeat_time(train, x, 4, &dest), std::logic_error)
      << "a destination carries no gradient";
}

}  // namespace
}  // namespace vkg::nn
