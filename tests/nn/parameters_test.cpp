#include "nn/parameters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "io/error.h"

namespace vkg::nn {
namespace {

using ::testing::HasSubstr;

// A conv with its BatchNorm, then a linear layer, registered in state_dict order as layers
// register themselves: running statistics interleaved with trainable tensors.
ParameterRegistry unsealed_network() {
  ParameterRegistry r;
  r.add("c1.conv.weight", {3, 2, 3}, Role::Trainable, Init::FanInUniform, 2 * 3);
  r.add("c1.conv.bias", {3}, Role::Trainable, Init::FanInUniform, 2 * 3);
  r.add("c1.bn.weight", {3}, Role::Trainable, Init::Ones);
  r.add("c1.bn.bias", {3}, Role::Trainable, Init::Zeros);
  r.add("c1.bn.running_mean", {3}, Role::RunningStat, Init::Zeros);
  r.add("c1.bn.running_var", {3}, Role::RunningStat, Init::Ones);
  r.add_batch_counter("c1.bn.num_batches_tracked");
  r.add("l2.weight", {1, 3}, Role::Trainable, Init::FanInUniform, 3);
  return r;
}

ParameterRegistry small_network() {
  ParameterRegistry r = unsealed_network();
  r.seal();
  return r;
}

TEST(ParameterRegistry, LaysOutAlignedTrainablePrefixThenStatistics) {
  ParameterRegistry r = small_network();
  // 18 weights -> [0, 18), padded to 20; each 3-float vector takes 4.
  EXPECT_EQ(r.at("c1.conv.weight").offset, 0u);
  EXPECT_EQ(r.at("c1.conv.bias").offset, 20u);
  EXPECT_EQ(r.at("c1.bn.weight").offset, 24u);
  EXPECT_EQ(r.at("c1.bn.bias").offset, 28u);
  EXPECT_EQ(r.at("l2.weight").offset, 32u) << "registered after the statistics, laid out before";
  EXPECT_EQ(r.trainable_floats(), 36u);
  EXPECT_EQ(r.at("c1.bn.running_mean").offset, 36u);
  EXPECT_EQ(r.at("c1.bn.running_var").offset, 40u);
  EXPECT_EQ(r.total_floats(), 44u);
  EXPECT_EQ(r.trainable_count(), 18u + 3 + 3 + 3 + 3);
  for (const auto& p : r.all()) EXPECT_EQ(p.offset % 4, 0u) << p.name;
}

TEST(ParameterRegistry, RefusesDuplicatesLateAdditionsAndEarlyLayoutQuestions) {
  ParameterRegistry r = unsealed_network();
  EXPECT_THROW(r.total_floats(), std::logic_error);
  EXPECT_THROW(r.add("c1.conv.bias", {3}, Role::Trainable, Init::Zeros), std::invalid_argument);
  EXPECT_THROW(r.add_batch_counter("c1.bn.running_var"), std::invalid_argument);
  EXPECT_THROW(r.add("x", {3}, Role::Trainable, Init::FanInUniform), std::invalid_argument);
  r.seal();
  EXPECT_THROW(r.add("late.weight", {3}, Role::Trainable, Init::Zeros), std::logic_error);
}

TEST(ParameterRegistry, InitialisesAsPyTorchDoes) {
  ParameterRegistry r = small_network();
  std::vector<float> a = r.initial_values(7), b = r.initial_values(7), c = r.initial_values(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const float bound = float(1 / std::sqrt(6.0));
  float largest = 0;
  for (uint64_t i = 0; i < 18; ++i) largest = std::max(largest, std::abs(a[i]));
  EXPECT_LE(largest, bound);
  EXPECT_GT(largest, 0.5f * bound) << "18 draws should reach well into the range";
  for (uint64_t i = 18; i < 20; ++i) EXPECT_EQ(a[i], 0.0f) << "padding";
  for (uint64_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a[24 + i], 1.0f);  // bn.weight
    EXPECT_EQ(a[28 + i], 0.0f);  // bn.bias
    EXPECT_EQ(a[36 + i], 0.0f);  // running_mean
    EXPECT_EQ(a[40 + i], 1.0f);  // running_var
  }
}

TEST(ParameterRegistry, SafetensorsRoundTripWithPyTorchNamesShapesAndCounters) {
  ParameterRegistry r = small_network();
  std::vector<float> flat = r.initial_values(3);
  io::SafeTensors file;
  file.tensors = r.to_safetensors(flat, "disc.", 42);
  ASSERT_EQ(file.tensors.size(), 8u);
  EXPECT_EQ(file.tensors[0].name, "disc.c1.conv.weight");
  EXPECT_EQ(file.tensors[0].shape, (std::vector<size_t>{3, 2, 3}));
  const io::SafeTensor* counter = file.find("disc.c1.bn.num_batches_tracked");
  ASSERT_NE(counter, nullptr);
  EXPECT_EQ(counter->dtype, "I64");
  EXPECT_TRUE(counter->shape.empty());

  io::SafeTensors parsed = io::parse_safetensors(io::serialize_safetensors(file), "w");
  std::vector<float> back(r.total_floats(), -1.0f);
  r.from_safetensors(parsed, "disc.", back, "w");
  for (const auto& p : r.all())
    for (uint64_t i = 0; i < p.numel(); ++i) EXPECT_EQ(back[p.offset + i], flat[p.offset + i]);
  EXPECT_EQ(r.names("disc.").size(), 8u);
}

TEST(ParameterRegistry, ReadingNamesTheMissingOrMisshapedTensor) {
  ParameterRegistry r = small_network();
  std::vector<float> flat = r.initial_values(3);
  auto message = [&](io::SafeTensors file) {
    std::vector<float> out(r.total_floats());
    try {
      r.from_safetensors(file, "", out, "w.safetensors");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  io::SafeTensors full;
  full.tensors = r.to_safetensors(flat, "", 0);

  io::SafeTensors missing = full;
  missing.tensors.erase(missing.tensors.begin() + 1);
  EXPECT_THAT(message(missing), HasSubstr("w.safetensors: missing tensor 'c1.conv.bias'"));

  io::SafeTensors misshaped = full;
  misshaped.tensors[0].shape = {3, 6};
  EXPECT_THAT(message(misshaped),
              HasSubstr("'c1.conv.weight' has shape [3, 6], expected [3, 2, 3]"));

  io::SafeTensors bare = full;  // a bare state dict without the counter loads
  bare.tensors.pop_back();
  EXPECT_EQ(message(bare), "no error");

  io::SafeTensors float_counter = full;
  float_counter.tensors.back() =
      io::make_safetensor("c1.bn.num_batches_tracked", std::span<const float>(flat.data(), 1), {});
  EXPECT_THAT(message(float_counter), HasSubstr("must be an I64 scalar, got F32"));
}

}  // namespace
}  // namespace vkg::nn
