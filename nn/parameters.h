#pragma once
// The parameter registry: every learned tensor of a network (and every BatchNorm running
// statistic) by its PyTorch state_dict name, with its shape and its place in one flat float
// buffer. Layers register as they are built, in state_dict order; seal() then lays the
// buffer out: trainable parameters first and contiguous, so the optimizer, the gradient
// buffer and the Adam moments cover them with one flat view each, then the running
// statistics (written by the BatchNorm kernels, never by the optimizer). Offsets are
// multiples of 4 floats (16 bytes), so every tensor starts where 4-float fetches may.
//
// Initialisation follows PyTorch's defaults: conv and linear weights and biases uniform in
// ±1/sqrt(fan_in) (kaiming_uniform_ with a = sqrt(5) reduces to that bound), BatchNorm weight
// 1 and bias 0, running mean 0 and variance 1. fan_in is the weight's size(1) times its
// kernel size, as torch computes it: for ConvTranspose1d (weight I x O x k) that is O * k.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "io/safetensors.h"

namespace vkg::nn {

enum class Init {
  FanInUniform,  // U(-1/sqrt(fan_in), 1/sqrt(fan_in))
  Ones,
  Zeros,
};

enum class Role {
  Trainable,    // in the optimizer's range, has a gradient
  RunningStat,  // BatchNorm running_mean / running_var
};

struct ParameterInfo {
  std::string name;
  std::vector<uint32_t> shape;
  Role role = Role::Trainable;
  Init init = Init::Zeros;
  uint32_t fan_in = 0;  // FanInUniform only
  uint64_t offset = 0;  // floats from the start of the flat buffer, once sealed
  uint64_t numel() const;
};

class ParameterRegistry {
 public:
  // Registers a tensor; names are unique. Returns its index (stable; infos move as more
  // are added).
  size_t add(std::string name, std::vector<uint32_t> shape, Role role, Init init,
             uint32_t fan_in = 0);
  // A BatchNorm's num_batches_tracked (PyTorch's int64 counter): not stored in the flat
  // buffer, written to checkpoints from the training step count.
  void add_batch_counter(std::string name);

  // Assigns the offsets; nothing can be added afterwards. Everything below that speaks of
  // offsets or the flat buffer needs a sealed registry.
  void seal();
  bool sealed() const { return sealed_; }

  const ParameterInfo& at(const std::string& name) const;
  const ParameterInfo& at(size_t index) const { return params_.at(index); }
  const std::vector<ParameterInfo>& all() const { return params_; }
  const std::vector<std::string>& batch_counters() const { return counters_; }
  // Every state_dict name this registry writes, each with `prefix` in front.
  std::vector<std::string> names(const std::string& prefix = {}) const;

  uint64_t trainable_floats() const;  // padded end of the trainable prefix
  uint64_t total_floats() const;
  uint64_t trainable_count() const;  // sum of trainable numel (no padding): PyTorch's count

  // Initial values of the whole flat buffer (padding zero), reproducible for a seed.
  std::vector<float> initial_values(uint64_t seed) const;

  // The flat buffer's tensors as safetensors F32 entries in registration order, plus each
  // batch counter as an I64 scalar holding `batches_tracked`.
  std::vector<io::SafeTensor> to_safetensors(std::span<const float> flat, const std::string& prefix,
                                             int64_t batches_tracked) const;
  // Fills `flat` (total_floats()) from a file's tensors named prefix + name: every tensor of
  // the registry must be present with its exact shape, F32 and finite. Batch counters are
  // optional (a bare state dict may omit them). Tensors the registry does not name are left
  // alone: the checkpoint reader, which knows every module, rejects the leftovers.
  void from_safetensors(const io::SafeTensors& file, const std::string& prefix,
                        std::span<float> flat, const std::string& where) const;

 private:
  std::vector<ParameterInfo> params_;
  std::map<std::string, size_t> index_;
  std::vector<std::string> counters_;
  void require_sealed(const char* what) const;

  uint64_t end_ = 0;
  uint64_t trainable_end_ = 0;
  bool sealed_ = false;
};

}  // namespace vkg::nn
