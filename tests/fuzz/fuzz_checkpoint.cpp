// libFuzzer target: a checkpoint read as generate, forward, train-step and train --resume
// read it, up to the point where a device is needed: the network's configuration from the
// tensors' shapes, the generator's tensors into the CPU-side flat buffer, Adam's moments,
// and the speaker model and step count in the metadata.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gesture/audio2gestures.h"
#include "gesture/checkpoint.h"
#include "gesture/weights.h"
#include "io/error.h"
#include "io/safetensors.h"
#include "nn/parameter_store.h"
#include "speaker/speaker_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string where = "input";
  vkg::io::SafeTensors file;
  try {
    file = vkg::io::parse_safetensors(std::string_view(reinterpret_cast<const char*>(data), size),
                                      where);
  } catch (const vkg::InputError&) {
    return 0;
  }
  try {
    const vkg::gesture::Audio2GesturesConfig config = vkg::gesture::weights_config(file, where);
    vkg::nn::ParameterStore store;
    vkg::gesture::Audio2Gestures net(store, config);
    store.registry().seal();
    std::vector<float> flat(store.registry().total_floats());
    vkg::gesture::read_generator_weights(file, store.registry(), flat, where);
    vkg::gesture::OptimizerState state;
    vkg::gesture::read_optimizer_state(file, "generator", store.registry().trainable_floats(),
                                       state, where);
  } catch (const vkg::InputError&) {
  }
  try {
    vkg::speaker::SpeakerModel::from_json(vkg::gesture::metadata(file, "vkgesture.speaker", where),
                                          where);
  } catch (const vkg::InputError&) {
  }
  return 0;
}
