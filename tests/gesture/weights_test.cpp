// Reading a generator's weights: the network's configuration comes from the tensors' shapes,
// so those shapes are checked whole before anything is laid out for them.
#include "gesture/weights.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "io/error.h"
#include "io/npy.h"
#include "nn/parameter_store.h"

namespace vkg::gesture {
namespace {

// Only the shapes matter here (the configuration is read before any values), so the
// tensors hold no data: a refused shape may describe gigabytes.
io::SafeTensor shaped(std::string name, std::vector<size_t> shape) {
  return {std::move(name), "F32", std::move(shape), {}};
}

io::SafeTensors config_tensors(std::vector<size_t> audio_c3, size_t body_outputs = 35) {
  io::SafeTensors file;
  file.tensors = {shaped("audio.c3.conv.weight", std::move(audio_c3)),
                  shaped("body.c3.weight", {body_outputs, 8, 1})};
  return file;
}

TEST(Weights, TheConfigurationComesFromTheShapes) {
  Audio2GesturesConfig seated = weights_config(config_tensors({16, 8, 4, 4}), "w");
  EXPECT_EQ(seated.width, 16u);
  EXPECT_FALSE(seated.translation);
  EXPECT_TRUE(weights_config(config_tensors({8, 4, 4, 4}, 38), "w").translation);
}

// Found by fuzz_checkpoint (tests/corpus/checkpoint/zero_sized_huge_width.safetensors): a
// zero-sized tensor of shape [2^20, 0, 4, 4] passed as a network of width 2^20, which the
// commands then laid out and allocated (terabytes) before reading a single tensor.
TEST(Weights, AShapeThatIsNotTheNetworksIsRefusedBeforeAnythingIsLaidOut) {
  const std::vector<std::vector<size_t>> bad = {{size_t(1) << 20, 0, 4, 4},
                                                {16, 0, 4, 4},
                                                {16, 8, 4},
                                                {16, 8, 4, 3},
                                                {16, 9, 4, 4},
                                                {4, 2, 4, 4},
                                                {2048, 1024, 4, 4}};
  for (const auto& shape : bad) {
    SCOPED_TRACE(io::shape_string(shape));
    try {
      weights_config(config_tensors(shape), "w.safetensors");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("w.safetensors: tensor 'audio.c3.conv.weight'"));
      EXPECT_THAT(e.what(), ::testing::HasSubstr("expected F32 [width, width / 2, 4, 4]"));
    }
  }
}

TEST(Weights, TheWidthTensorMustBeFloat32) {
  io::SafeTensors file = config_tensors({16, 8, 4, 4});
  file.tensors[0].dtype = "BOOL";  // a quarter of the bytes for the same shape
  try {
    weights_config(file, "w.safetensors");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("of BOOL, expected F32"));
  }
}

TEST(Weights, MissingTensorsAreNamedWithoutADevice) {
  nn::ParameterStore store;
  Audio2Gestures net(store, {.width = 8});
  store.registry().seal();
  std::vector<float> flat(store.registry().total_floats());
  try {
    read_generator_weights(config_tensors({8, 4, 4, 4}), store.registry(), flat, "w.safetensors");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr("w.safetensors: missing tensor 'audio.c1.conv.weight'"));
  }
}

}  // namespace
}  // namespace vkg::gesture
