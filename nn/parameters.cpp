#include "nn/parameters.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "io/error.h"

namespace vkg::nn {
namespace {

constexpr uint64_t kAlignFloats = 4;

uint64_t align_up(uint64_t floats) {
  return (floats + kAlignFloats - 1) / kAlignFloats * kAlignFloats;
}

std::vector<size_t> wide(const std::vector<uint32_t>& shape) {
  return {shape.begin(), shape.end()};
}

}  // namespace

uint64_t ParameterInfo::numel() const {
  uint64_t n = 1;
  for (uint32_t d : shape) n *= d;
  return n;
}

size_t ParameterRegistry::add(std::string name, std::vector<uint32_t> shape, Role role, Init init,
                              uint32_t fan_in) {
  if (sealed_) throw std::logic_error("parameter '" + name + "' added after the layout was sealed");
  if (index_.count(name) || std::find(counters_.begin(), counters_.end(), name) != counters_.end())
    throw std::invalid_argument("parameter '" + name + "' registered twice");
  if (init == Init::FanInUniform && fan_in == 0)
    throw std::invalid_argument("parameter '" + name + "': FanInUniform needs a fan_in");
  index_[name] = params_.size();
  params_.push_back({std::move(name), std::move(shape), role, init, fan_in, 0});
  return params_.size() - 1;
}

void ParameterRegistry::seal() {
  if (sealed_) return;
  uint64_t at = 0;
  for (Role region : {Role::Trainable, Role::RunningStat}) {
    for (auto& p : params_)
      if (p.role == region) {
        p.offset = at;
        at = align_up(at + p.numel());
      }
    if (region == Role::Trainable) trainable_end_ = at;
  }
  end_ = at;
  sealed_ = true;
}

void ParameterRegistry::require_sealed(const char* what) const {
  if (!sealed_) throw std::logic_error(std::string(what) + " needs a sealed parameter registry");
}

uint64_t ParameterRegistry::trainable_floats() const {
  require_sealed("trainable_floats");
  return trainable_end_;
}

uint64_t ParameterRegistry::total_floats() const {
  require_sealed("total_floats");
  return end_;
}

void ParameterRegistry::add_batch_counter(std::string name) {
  if (sealed_) throw std::logic_error("counter '" + name + "' added after the layout was sealed");
  if (index_.count(name) || std::find(counters_.begin(), counters_.end(), name) != counters_.end())
    throw std::invalid_argument("parameter '" + name + "' registered twice");
  counters_.push_back(std::move(name));
}

const ParameterInfo& ParameterRegistry::at(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) throw std::out_of_range("no parameter named '" + name + "'");
  return params_[it->second];
}

uint64_t ParameterRegistry::trainable_count() const {
  uint64_t n = 0;
  for (const auto& p : params_)
    if (p.role == Role::Trainable) n += p.numel();
  return n;
}

std::vector<float> ParameterRegistry::initial_values(uint64_t seed) const {
  std::vector<float> flat(total_floats(), 0.0f);
  std::mt19937_64 rng(seed);
  for (const auto& p : params_) {
    float* out = flat.data() + p.offset;
    switch (p.init) {
      case Init::FanInUniform: {
        double bound = 1.0 / std::sqrt(double(p.fan_in));
        std::uniform_real_distribution<double> u(-bound, bound);
        for (uint64_t i = 0; i < p.numel(); ++i) out[i] = float(u(rng));
        break;
      }
      case Init::Ones:
        std::fill(out, out + p.numel(), 1.0f);
        break;
      case Init::Zeros:
        break;
    }
  }
  return flat;
}

std::vector<io::SafeTensor> ParameterRegistry::to_safetensors(std::span<const float> flat,
                                                              const std::string& prefix,
                                                              int64_t batches_tracked) const {
  if (flat.size() != total_floats())
    throw std::invalid_argument("parameter buffer of " + std::to_string(flat.size()) +
                                " floats, the registry lays out " + std::to_string(end_));
  std::vector<io::SafeTensor> out;
  for (const auto& p : params_)
    out.push_back(
        io::make_safetensor(prefix + p.name, flat.subspan(p.offset, p.numel()), wide(p.shape)));
  for (const auto& c : counters_)
    out.push_back(
        io::make_safetensor(prefix + c, std::span<const int64_t>(&batches_tracked, 1), {}));
  return out;
}

void ParameterRegistry::from_safetensors(const io::SafeTensors& file, const std::string& prefix,
                                         std::span<float> flat, const std::string& where) const {
  if (flat.size() != total_floats())
    throw std::invalid_argument("parameter buffer of " + std::to_string(flat.size()) +
                                " floats, the registry lays out " + std::to_string(end_));
  for (const auto& p : params_) {
    std::vector<float> values = io::read_f32(file.at(prefix + p.name, where), wide(p.shape), where);
    // A variance below zero would make BatchNorm's 1/sqrt(var + eps) NaN in eval mode.
    if (p.name.ends_with(".running_var"))
      for (size_t i = 0; i < values.size(); ++i)
        if (values[i] < 0)
          throw InputError(where + ": tensor '" + prefix + p.name + "' element " +
                           std::to_string(i) + " = " + std::to_string(values[i]) +
                           "; a variance is never negative");
    std::copy(values.begin(), values.end(), flat.begin() + std::ptrdiff_t(p.offset));
  }
  for (const auto& c : counters_) {
    const io::SafeTensor* t = file.find(prefix + c);
    if (t && (t->dtype != "I64" || t->size() != 1))
      throw InputError(where + ": tensor '" + t->name + "' must be an I64 scalar, got " + t->dtype);
  }
}

std::vector<std::string> ParameterRegistry::names(const std::string& prefix) const {
  std::vector<std::string> out;
  for (const auto& p : params_) out.push_back(prefix + p.name);
  for (const auto& c : counters_) out.push_back(prefix + c);
  return out;
}

}  // namespace vkg::nn
