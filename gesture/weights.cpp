#include "gesture/weights.h"

#include <cstring>
#include <set>

#include "io/error.h"
#include "io/npy.h"

namespace vkg::gesture {
namespace {

// Prefixes of the other modules a full checkpoint carries.
constexpr const char* kOtherModules[] = {"disc.", "optim."};

// train's --width limit (the paper's network is 256 wide). The layout grows with the width
// squared, several times faster than this one tensor, so a wider claim is refused before it
// is laid out rather than after gigabytes are allocated for it.
constexpr size_t kMaxWidth = 1024;

bool belongs_elsewhere(const std::string& name) {
  for (const char* prefix : kOtherModules)
    if (name.starts_with(prefix)) return true;
  return false;
}

}  // namespace

Audio2GesturesConfig weights_config(const io::SafeTensors& file, const std::string& where) {
  const io::SafeTensor& body = file.at("body.c3.weight", where);
  const io::SafeTensor& audio = file.at("audio.c3.conv.weight", where);
  Audio2GesturesConfig config;
  // The whole shape, not just the width: a zero-sized tensor could otherwise claim any width
  // and have the caller lay out (and allocate) a network that size before any other check.
  const size_t width = audio.shape.size() == 4 ? audio.shape[0] : 0;
  if (audio.dtype != "F32" || width < 8 || width > kMaxWidth || audio.shape[1] != width / 2 ||
      audio.shape[2] != 4 || audio.shape[3] != 4)
    throw InputError(where + ": tensor 'audio.c3.conv.weight' has shape " +
                     io::shape_string(audio.shape) + " of " + audio.dtype +
                     ", expected F32 [width, width / 2, 4, 4] with width from 8 to " +
                     std::to_string(kMaxWidth));
  config.width = uint32_t(width);
  if (body.shape.empty() || (body.shape[0] != 35 && body.shape[0] != 38))
    throw InputError(where + ": tensor 'body.c3.weight' has " +
                     (body.shape.empty() ? std::string("no") : std::to_string(body.shape[0])) +
                     " outputs, expected 35 (seated) or 38 (standing, with translation)");
  config.translation = body.shape[0] == 38;
  return config;
}

int64_t load_generator_weights(const io::SafeTensors& file, nn::ParameterStore& store,
                               const std::string& where) {
  std::vector<float> flat(store.registry().total_floats());
  const int64_t batches = read_generator_weights(file, store.registry(), flat, where);
  store.upload(flat);
  return batches;
}

int64_t read_generator_weights(const io::SafeTensors& file, const nn::ParameterRegistry& registry,
                               std::span<float> flat, const std::string& where) {
  registry.from_safetensors(file, "", flat, where);

  std::vector<std::string> names = registry.names();
  std::set<std::string> known(names.begin(), names.end());
  for (const io::SafeTensor& t : file.tensors)
    if (!known.count(t.name) && !belongs_elsewhere(t.name))
      throw InputError(
          where + ": tensor '" + t.name +
          "' is not a parameter of the audio2gestures generator (docs/design.md's table)");

  int64_t batches = 0;
  bool seen = false;
  for (const std::string& name : registry.batch_counters()) {
    const io::SafeTensor* t = file.find(name);
    if (!t) continue;
    int64_t count = 0;
    std::memcpy(&count, t->data.data(), sizeof count);
    if (seen && count != batches)
      throw InputError(where + ": num_batches_tracked differs between BatchNorm layers (" +
                       std::to_string(batches) + " and " + std::to_string(count) + " at '" + name +
                       "')");
    if (count < 0) throw InputError(where + ": tensor '" + name + "' is negative");
    batches = count;
    seen = true;
  }
  return batches;
}

io::SafeTensors generator_state_dict(const nn::ParameterStore& store, int64_t batches_tracked) {
  io::SafeTensors file;
  file.tensors = store.registry().to_safetensors(store.download(), "", batches_tracked);
  return file;
}

}  // namespace vkg::gesture
