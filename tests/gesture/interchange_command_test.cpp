// `vkgesture forward` and `vkgesture train-step` as a researcher checking this system
// against another framework runs them: safetensors state dicts in and out, results against
// the CPU reference network, and clear errors for files laid out for something else.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "conformance/conformance.h"
#include "gesture/audio2gestures.h"
#include "gesture/reference/audio2gestures.h"
#include "gesture/weights.h"
#include "io/npy.h"
#include "io/npz.h"
#include "io/safetensors.h"
#include "nn/reference/widen.h"
#include "tests/common/test_device.h"

namespace vkg::gesture {
namespace {

using conformance::random_floats;
using ::testing::HasSubstr;

std::filesystem::path scratch() {
  auto dir =
      std::filesystem::temp_directory_path() / ("vkg_interchange_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

struct Result {
  int status;
  std::string stderr_text;
};

Result run(const std::string& args) {
  auto err = scratch() / "stderr.txt";
  std::string command =
      std::string(VKGESTURE_BINARY) + " " + args + " > /dev/null 2> " + err.string();
  int status = std::system(command.c_str());
  std::ifstream in(err);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1,
          std::string(std::istreambuf_iterator<char>(in), {})};
}

// Weights of a generator of `width`, as a bare or a full state dict.
std::vector<float> write_weights(const std::filesystem::path& path, uint32_t width, uint64_t seed,
                                 bool with_counters, nn::ParameterRegistry* layout = nullptr) {
  nn::ParameterStore store;
  Audio2Gestures net(store, {.width = width});
  store.allocate(testing_support::device(), seed);
  io::SafeTensors file = generator_state_dict(store, 7);
  if (!with_counters)
    std::erase_if(file.tensors, [](const io::SafeTensor& t) { return t.dtype == "I64"; });
  io::write_safetensors(path, file);
  if (layout) *layout = store.registry();
  return store.download();
}

TEST(InterchangeCommands, ForwardMatchesTheReferenceFromABareStateDict) {
  auto dir = scratch();
  nn::ParameterRegistry layout;
  std::vector<float> flat = write_weights(dir / "w.safetensors", 256, 3, false, &layout);
  auto features = random_floats(128 * 29, 8, -2.0f, 2.0f), pose = random_floats(59, 9);
  io::write_npy(dir / "f.npy", io::make_array(std::span<const float>(features), {128, 29}));
  io::write_npy(dir / "p.npy", io::make_array(std::span<const float>(pose), {59}));
  Result r = run("forward --weights " + (dir / "w.safetensors").string() + " --features " +
                 (dir / "f.npy").string() + " --initial-pose " + (dir / "p.npy").string() +
                 " --out " + (dir / "y.npy").string());
  ASSERT_EQ(r.status, 0) << r.stderr_text;
  io::Array y = io::read_npy(dir / "y.npy");
  EXPECT_EQ(y.dtype, "<f4");
  ASSERT_EQ(y.shape, (std::vector<size_t>{69, 128}));
  std::vector<float> got = io::to_float(y, "y");

  reference::Audio2GesturesReference ref(layout, flat, {}, false);
  auto want = ref.forward(nn::reference::widen(features), nn::reference::widen(pose), 1);
  std::vector<double> all = want.face;
  all.insert(all.end(), want.body.begin(), want.body.end());
  all.insert(all.end(), want.hands.begin(), want.hands.end());
  double worst = 0, scale = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    worst = std::max(worst, std::abs(got[i] - all[i]));
    scale = std::max(scale, std::abs(all[i]));
  }
  EXPECT_LT(worst / scale, 2e-5);
}

TEST(InterchangeCommands, TrainStepWritesAPyTorchStateDictOneSgdStepOn) {
  auto dir = scratch();
  nn::ParameterRegistry layout;
  std::vector<float> before = write_weights(dir / "w16.safetensors", 16, 4, true, &layout);
  const size_t n = 2;
  auto features = random_floats(n * 128 * 29, 10, -2.0f, 2.0f);
  auto pose = random_floats(n * 59, 11), target = random_floats(n * 69 * 128, 12, -3.0f, 3.0f);
  io::write_npz(dir / "batch.npz",
                {{"features", io::make_array(std::span<const float>(features), {n, 128, 29})},
                 {"initial_pose", io::make_array(std::span<const float>(pose), {n, 59})},
                 {"target", io::make_array(std::span<const float>(target), {n, 69, 128})}});
  Result r = run("train-step --weights " + (dir / "w16.safetensors").string() + " --batch " +
                 (dir / "batch.npz").string() + " --optimizer sgd --lr 0.1 --out " +
                 (dir / "w2.safetensors").string());
  ASSERT_EQ(r.status, 0) << r.stderr_text;
  io::SafeTensors out = io::read_safetensors(dir / "w2.safetensors");

  // Every state_dict entry is there with PyTorch's dtype; the counters moved by one.
  EXPECT_EQ(out.tensors.size(), layout.names().size());
  const io::SafeTensor& counter = out.at("audio.unet.up.3.bn.num_batches_tracked", "w2");
  ASSERT_EQ(counter.dtype, "I64");
  int64_t count = 0;
  std::memcpy(&count, counter.data.data(), 8);
  EXPECT_EQ(count, 8);

  // Against the reference: running statistics from the batch, parameters moved by -lr * grad.
  reference::Audio2GesturesReference ref(layout, before, {.width = 16}, true);
  auto y = ref.forward(nn::reference::widen(features), nn::reference::widen(pose), n);
  reference::Audio2GesturesReference::Output dy{y.face, y.body, y.hands};
  const double count_all = double(n) * 69 * 128;
  uint32_t channel = 0;
  for (auto [v, d] : {std::pair{&y.face, &dy.face}, {&y.body, &dy.body}, {&y.hands, &dy.hands}}) {
    uint32_t channels = uint32_t(v->size() / (n * 128));
    for (size_t b = 0; b < n; ++b)
      for (uint32_t c = 0; c < channels; ++c)
        for (uint32_t t = 0; t < 128; ++t) {
          size_t at = (b * channels + c) * 128 + t;
          double diff = (*v)[at] - target[(b * 69 + channel + c) * 128 + t];
          (*d)[at] = ((diff > 0) - (diff < 0)) / count_all;
        }
    channel += channels;
  }
  std::vector<double> grads = ref.backward(dy);
  for (const auto& info : layout.all()) {
    std::vector<float> got = io::read_f32(
        out.at(info.name, "w2"), std::vector<size_t>(info.shape.begin(), info.shape.end()), "w2");
    double worst = 0, scale = 0;
    for (uint64_t i = 0; i < info.numel(); ++i) {
      double want = info.role == nn::Role::Trainable
                        ? -0.1 * grads[info.offset + i]
                        : ref.values()[info.offset + i] - before[info.offset + i];
      double moved = double(got[i]) - before[info.offset + i];
      worst = std::max(worst, std::abs(moved - want));
      scale = std::max(scale, std::abs(want));
    }
    EXPECT_LT(worst, 1e-4 * scale + 2.4e-7) << info.name;
  }
}

TEST(InterchangeCommands, FilesLaidOutForAnotherNetworkAreNamed) {
  auto dir = scratch() / "bad";
  std::filesystem::create_directories(dir);
  write_weights(dir / "w.safetensors", 16, 5, true);
  io::SafeTensors file = io::read_safetensors(dir / "w.safetensors");
  auto f = random_floats(128 * 29, 1);
  io::write_npy(dir / "f.npy", io::make_array(std::span<const float>(f), {128, 29}));
  io::write_npy(dir / "p58.npy", io::make_array(std::span<const float>(f.data(), 58), {58}));
  io::write_npy(dir / "p.npy", io::make_array(std::span<const float>(f.data(), 59), {59}));
  auto forward = [&](const std::string& weights, const std::string& pose) {
    return run("forward --weights " + (dir / weights).string() + " --features " +
               (dir / "f.npy").string() + " --initial-pose " + (dir / pose).string() + " --out " +
               (dir / "y.npy").string());
  };

  Result r = forward("w.safetensors", "p58.npy");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("p58.npy: expected shape [59]"));

  io::SafeTensors missing = file;
  std::erase_if(missing.tensors, [](const io::SafeTensor& t) { return t.name == "pose.l2.bias"; });
  io::write_safetensors(dir / "missing.safetensors", missing);
  r = forward("missing.safetensors", "p.npy");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("missing tensor 'pose.l2.bias'"));

  io::SafeTensors extra = file;
  extra.tensors.push_back(
      io::make_safetensor("decoder.c9.weight", std::span<const float>(f.data(), 3), {3}));
  io::write_safetensors(dir / "extra.safetensors", extra);
  r = forward("extra.safetensors", "p.npy");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("'decoder.c9.weight' is not a parameter"));

  io::SafeTensors nan = file;
  reinterpret_cast<float*>(nan.tensors[3].data.data())[0] = std::nanf("");
  io::write_safetensors(dir / "nan.safetensors", nan);
  r = forward("nan.safetensors", "p.npy");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("non-finite"));

  std::ofstream(dir / "short.safetensors") << "abc";
  r = forward("short.safetensors", "p.npy");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("short.safetensors: not a safetensors file"));
  EXPECT_FALSE(std::filesystem::exists(dir / "y.npy")) << "no output after failures";
}

}  // namespace
}  // namespace vkg::gesture
