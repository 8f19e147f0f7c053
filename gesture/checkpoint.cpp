#include "gesture/checkpoint.h"

#include <charconv>
#include <cstring>

#include "io/error.h"

namespace vkg::gesture {
namespace {

void add_optimizer(io::SafeTensors& file, const std::string& name, const OptimizerState& s) {
  if (s.m.empty()) return;
  file.tensors.push_back(
      io::make_safetensor("optim." + name + ".m", std::span<const float>(s.m), {s.m.size()}));
  file.tensors.push_back(
      io::make_safetensor("optim." + name + ".v", std::span<const float>(s.v), {s.v.size()}));
  file.tensors.push_back(
      io::make_safetensor("optim." + name + ".step", std::span<const int64_t>(&s.step, 1), {}));
}

}  // namespace

io::SafeTensors make_checkpoint(const CheckpointParts& parts) {
  io::SafeTensors file;
  file.tensors = parts.generator->registry().to_safetensors(parts.generator->download(), "",
                                                            parts.generator_batches);
  if (parts.discriminator) {
    auto d = parts.discriminator->registry().to_safetensors(parts.discriminator->download(),
                                                            "disc.", parts.discriminator_batches);
    file.tensors.insert(file.tensors.end(), d.begin(), d.end());
  }
  add_optimizer(file, "generator", parts.generator_optimizer);
  add_optimizer(file, "discriminator", parts.discriminator_optimizer);
  file.metadata = parts.metadata;
  file.metadata["format"] = "pt";
  return file;
}

void write_checkpoint(const std::filesystem::path& path, const CheckpointParts& parts) {
  io::write_safetensors(path, make_checkpoint(parts));
}

bool read_optimizer_state(const io::SafeTensors& file, const std::string& name, uint64_t floats,
                          OptimizerState& state, const std::string& where) {
  const std::string prefix = "optim." + name + ".";
  if (!file.find(prefix + "m")) return false;
  state.m = io::read_f32(file.at(prefix + "m", where), {floats}, where);
  state.v = io::read_f32(file.at(prefix + "v", where), {floats}, where);
  const io::SafeTensor& step = file.at(prefix + "step", where);
  if (step.dtype != "I64" || step.size() != 1)
    throw InputError(where + ": tensor '" + step.name + "' must be an I64 scalar");
  std::memcpy(&state.step, step.data.data(), 8);
  if (state.step < 0) throw InputError(where + ": tensor '" + step.name + "' is negative");
  for (float v : state.v)
    if (v < 0)
      throw InputError(where + ": tensor '" + prefix + "v' holds a negative second moment");
  return true;
}

const std::string& metadata(const io::SafeTensors& file, const std::string& key,
                            const std::string& where) {
  auto it = file.metadata.find(key);
  if (it == file.metadata.end())
    throw InputError(where + ": no __metadata__ '" + key +
                     "' (weights without training metadata: a bare state dict?)");
  return it->second;
}

int64_t checkpoint_step(const io::SafeTensors& file, const std::string& where) {
  // More steps than any run makes (a step takes milliseconds at least), small enough that the
  // BatchNorm counters stay far from overflowing int64.
  constexpr int64_t kMaxSteps = 1'000'000'000'000;
  const std::string& step = metadata(file, "vkgesture.step", where);
  int64_t value = -1;
  const auto [end, error] = std::from_chars(step.data(), step.data() + step.size(), value);
  if (error != std::errc() || end != step.data() + step.size() || value < 0 || value > kMaxSteps)
    throw InputError(where + ": __metadata__ 'vkgesture.step' is '" + step +
                     "'; expected a step count from 0 to " + std::to_string(kMaxSteps));
  return value;
}

}  // namespace vkg::gesture
