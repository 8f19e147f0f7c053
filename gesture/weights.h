#pragma once
// The generator's weights as a PyTorch state dict in a .safetensors file: the tensors of
// docs/design.md's table under their state_dict names, BatchNorm's num_batches_tracked as I64
// scalars (optional when reading: a bare state dict may leave them out). A full training
// checkpoint holds more beside them — the discriminator under "disc.", optimizer state
// under "optim." — which this reader leaves alone; any other tensor is an error, since it
// means the file is laid out for another network.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "gesture/audio2gestures.h"
#include "io/safetensors.h"

namespace vkg::gesture {

// The configuration a file's tensors were made for (the width of body.c3 tells a standing
// speaker's network, 38 outputs, from a seated one's, 35).
Audio2GesturesConfig weights_config(const io::SafeTensors& file, const std::string& where);

// Reads the generator's tensors into an allocated store laid out for the same configuration;
// returns the BatchNorm batch count the file records (0 when it has none).
int64_t load_generator_weights(const io::SafeTensors& file, nn::ParameterStore& store,
                               const std::string& where);

// The same into a flat buffer of registry.total_floats() values, on the CPU (no device).
int64_t read_generator_weights(const io::SafeTensors& file, const nn::ParameterRegistry& registry,
                               std::span<float> flat, const std::string& where);

// The store's tensors, with every num_batches_tracked set to `batches_tracked`.
io::SafeTensors generator_state_dict(const nn::ParameterStore& store, int64_t batches_tracked);

}  // namespace vkg::gesture
