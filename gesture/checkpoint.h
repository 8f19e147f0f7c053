#pragma once
// A training checkpoint is one .safetensors file:
//   <state_dict names>            the generator (gesture/weights.h), PyTorch names, shapes, dtypes
//   disc.<names>                  the discriminator (when trained with the GAN)
//   optim.generator.m / .v        Adam's moments over the generator's trainable prefix, F32
//   optim.discriminator.m / .v    likewise; optim.*.step (I64) the optimizer's step count
//   __metadata__                  "format": "pt"; "vkgesture.config": the network and training
//                                 options (JSON); "vkgesture.speaker": the speaker model (JSON:
//                                 basis, statistics, constants); "vkgesture.step"; and
//                                 "vkgesture.initial_poses": training frames generation may
//                                 start from (JSON array of normalised poses)
// A PyTorch module laid out as docs/design.md's table loads the generator's tensors with
// load_state_dict(strict=True) after dropping the "disc." and "optim." entries.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/safetensors.h"
#include "nn/parameter_store.h"

namespace vkg::gesture {

struct OptimizerState {
  std::vector<float> m, v;
  int64_t step = 0;
};

struct CheckpointParts {
  const nn::ParameterStore* generator = nullptr;
  const nn::ParameterStore* discriminator = nullptr;  // null without the GAN
  OptimizerState generator_optimizer, discriminator_optimizer;
  // num_batches_tracked of each network's BatchNorm layers (each training forward counts).
  int64_t generator_batches = 0, discriminator_batches = 0;
  std::map<std::string, std::string> metadata;
};

io::SafeTensors make_checkpoint(const CheckpointParts& parts);
// Writes atomically.
void write_checkpoint(const std::filesystem::path& path, const CheckpointParts& parts);

// Reads an optimizer's moments of `floats` values each under "optim.<name>."; returns false
// when the file has none (weights without training state).
bool read_optimizer_state(const io::SafeTensors& file, const std::string& name, uint64_t floats,
                          OptimizerState& state, const std::string& where);

// The metadata value under `key`, or an InputError naming the file and key.
const std::string& metadata(const io::SafeTensors& file, const std::string& key,
                            const std::string& where);

// The step count under "vkgesture.step": a plain count from 0 to 10^12, or an InputError. A
// crafted one must not index the batch buffers out of bounds (step % 2) or overflow the
// BatchNorm counters (3 per step); train --resume checks it before it makes the device, so a
// bad checkpoint is refused at once.
int64_t checkpoint_step(const io::SafeTensors& file, const std::string& where);

}  // namespace vkg::gesture
