#include "gesture/trainer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "gesture/generate.h"
#include "gesture/weights.h"
#include "io/error.h"
#include "metrics/metrics.h"
#include "speaker/motion_vector.h"

namespace vkg::gesture {
namespace {

using speaker::WindowStart;

constexpr size_t kInitialPoses = 16;

// Sums of |y - target| per part (face, body, hands) over whole validation clips, and the
// upper-body joints' L1div and jitter weighted by frames (as metrics::evaluate pools them),
// generated and target.
struct ClipSums {
  const Audio2GesturesConfig& c;
  double sums[3] = {0, 0, 0};
  double l1div[2] = {0, 0}, jitter[2] = {0, 0};
  size_t clips = 0, frames = 0;
  // One clip: frames x outputs values (frame-major) and its joints.
  void add(std::span<const float> y, std::span<const float> target,
           const metrics::JointTrack& y_joints, const metrics::JointTrack& target_joints) {
    const uint32_t outputs = c.outputs(), face = c.face(), body_end = face + c.body();
    for (size_t at = 0; at < target.size(); ++at) {
      const uint32_t ch = uint32_t(at % outputs);
      sums[ch < face ? 0 : ch < body_end ? 1 : 2] += std::abs(double(y[at]) - target[at]);
    }
    const size_t clip_frames = target.size() / outputs;
    const double weight = double(clip_frames);
    l1div[0] += metrics::l1_div(y_joints) * weight;
    l1div[1] += metrics::l1_div(target_joints) * weight;
    jitter[0] += metrics::jitter(y_joints) * weight;
    jitter[1] += metrics::jitter(target_joints) * weight;
    ++clips;
    frames += clip_frames;
  }
  ValidationL1 mean() const {
    ValidationL1 v;
    v.clips = clips;
    if (frames == 0) return v;
    v.face = sums[0] / (double(frames) * c.face());
    v.body = sums[1] / (double(frames) * c.body());
    v.hands = sums[2] / (double(frames) * c.hands());
    v.liveliness = l1div[1] > 0 ? l1div[0] / l1div[1] : 0;
    v.jitter = jitter[1] > 0 ? jitter[0] / jitter[1] : 0;
    return v;
  }
};

}  // namespace

std::string TrainOptions::to_json() const {
  nlohmann::json j = {{"batch", batch},
                      {"sigma", sigma},
                      {"noise_frames", noise_frames},
                      {"window_starts", window_starts},
                      {"gan", gan},
                      {"lr", lr},
                      {"seed", seed},
                      {"width", width},
                      {"validation_fraction", validation_fraction},
                      {"w_l1", losses.w_l1},
                      {"w_velocity", losses.w_velocity},
                      {"w_first", losses.w_first},
                      {"w_gan", losses.w_gan}};
  return j.dump();
}

TrainOptions TrainOptions::from_json(const std::string& text, const std::string& where) {
  const std::string key = where + ": __metadata__ 'vkgesture.config'";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(key + " is not JSON: " + e.what());
  }
  if (!j.is_object()) throw InputError(key + " is not a JSON object");
  auto field = [&](const char* name) -> const nlohmann::json& {
    if (!j.contains(name)) throw InputError(key + " has no '" + name + "'");
    return j.at(name);
  };
  auto number = [&](const char* name, double low, double high) {
    const nlohmann::json& v = field(name);
    const double x = v.is_number() ? v.get<double>() : std::nan("");
    if (!(x >= low && x <= high))
      throw InputError(key + " '" + name + "' is " + v.dump() + "; expected a number in [" +
                       nlohmann::json(low).dump() + ", " + nlohmann::json(high).dump() + "]");
    return x;
  };
  auto count = [&](const char* name, uint64_t low, uint64_t high) {
    const nlohmann::json& v = field(name);
    if (!v.is_number_unsigned() || v.get<uint64_t>() < low || v.get<uint64_t>() > high)
      throw InputError(key + " '" + name + "' is " + v.dump() + "; expected a count from " +
                       std::to_string(low) + " to " + std::to_string(high));
    return v.get<uint64_t>();
  };
  TrainOptions o;
  // The ranges of train's options (tools/cmd_train.cpp).
  o.batch = uint32_t(count("batch", 1, 256));
  o.sigma = number("sigma", 0.0, 2.0);
  o.noise_frames = uint32_t(count("noise_frames", 1, 1u << 20));
  if (!field("gan").is_boolean()) throw InputError(key + " 'gan' is not true or false");
  o.gan = field("gan").get<bool>();
  o.lr = number("lr", 1e-8, 1.0);
  o.seed = count("seed", 0, std::numeric_limits<uint64_t>::max());
  o.width = uint32_t(count("width", 8, 1024));
  // Checkpoints written before the split was recorded used the default.
  if (j.contains("validation_fraction"))
    o.validation_fraction = number("validation_fraction", 0.0, 0.9);
  const double big = std::numeric_limits<double>::max();
  o.losses.w_l1 = number("w_l1", 0.0, big);
  o.losses.w_velocity = number("w_velocity", 0.0, big);
  o.losses.w_first = number("w_first", 0.0, big);
  o.losses.w_gan = number("w_gan", 0.0, big);
  // Checkpoints written before window starts were a choice drew the strided ones.
  if (j.contains("window_starts")) {
    const nlohmann::json& v = j.at("window_starts");
    if (!v.is_string() || (v != "any" && v != "strided"))
      throw InputError(key + " 'window_starts' is " + v.dump() +
                       "; expected \"any\" or \"strided\"");
    o.window_starts = v.get<std::string>();
  }
  return o;
}

Trainer::Trainer(Device& device, const speaker::Dataset& data, const body::Model& body,
                 const TrainOptions& options, parallel::Communicator& ranks)
    : device_(device),
      ranks_(ranks),
      communication_start_(ranks.seconds()),
      data_(data),
      body_(body),
      joint_subset_(body::joint_subset(body)),
      options_(options) {
  if (data.training_windows().empty())
    throw InputError("the dataset has no training window: every training clip is shorter than " +
                     std::to_string(speaker::kWindow) + " frames");
  if (options.batch == 0) throw InputError("--batch must be at least 1");
  const uint32_t shares = uint32_t(ranks.size());
  if (options.batch % shares != 0)
    throw InputError("--batch " + std::to_string(options.batch) + " does not split over " +
                     std::to_string(shares) + " ranks: expected a multiple of " +
                     std::to_string(shares));
  config_.translation = data.speaker().layout.standing;
  config_.width = options.width;
  if (int(config_.outputs()) != data.parameters())
    throw std::logic_error("dataset parameters do not match the network's outputs");
  generator_ = std::make_unique<Audio2Gestures>(g_store_, config_);
  g_store_.allocate(device, options.seed);
  Dr2Options losses = options.losses;
  losses.gan = options.gan;
  losses.generator = {options.lr, options.gan ? 0.5 : 0.9, 0.999};
  losses.discriminator = {options.lr, 0.5, 0.999};
  if (options.gan) {
    discriminator_ = std::make_unique<PatchDiscriminator>(d_store_, config_.outputs());
    d_store_.allocate(device, options.seed + 1);
  }
  step_ = std::make_unique<Dr2Step>(device, *generator_, g_store_, discriminator_.get(),
                                    options.gan ? &d_store_ : nullptr, options.batch / shares,
                                    losses, DataParallel{&ranks, options.sync_batchnorm});
  for (const speaker::Clip& clip : data.clips())
    target_joints_.push_back(clip.validation && clip.frames > 0 ? joints(clip.params)
                                                                : metrics::JointTrack{});
}

Trainer::~Trainer() = default;

void Trainer::draw(int64_t step, TrainingBatch& batch) const {
  draw_training_batch(data_, config_, options_.batch,
                      {options_.sigma, options_.noise_frames, options_.window_starts == "any"},
                      options_.seed, step, batch);
}

Dr2Losses Trainer::step() {
  TrainingBatch& now = batches_[steps_ % 2];
  if (prepared_ != steps_) draw(steps_, now);
  // This rank's windows of the batch.
  const size_t share = step_->batch(), first = size_t(ranks_.rank()) * share;
  auto mine = [&](const std::vector<float>& all) {
    const size_t per_window = all.size() / options_.batch;
    return std::span<const float>(all).subspan(first * per_window, share * per_window);
  };
  const Ticket ticket = step_->start({mine(now.features), mine(now.pose_x), mine(now.target_x),
                                      mine(now.pose_y), mine(now.real_y)});
  // The next batch is drawn while the device runs this step.
  draw(steps_ + 1, batches_[(steps_ + 1) % 2]);
  prepared_ = steps_ + 1;
  Dr2Losses losses = step_->finish(ticket);
  if (ranks_.size() > 1) {
    // Each rank's losses are its share's means; the batch's are their mean.
    double all[] = {losses.face,    losses.body,    losses.hands,         losses.velocity,
                    losses.first_x, losses.first_y, losses.gan_generator, losses.gan_discriminator};
    ranks_.sum(all);
    for (double& v : all) v /= ranks_.size();
    losses = {all[0], all[1], all[2], all[3], all[4], all[5], all[6], all[7]};
  }
  ++steps_;
  return losses;
}

metrics::JointTrack Trainer::joints(std::span<const float> normalised) const {
  return metrics::joint_track(body_, joint_subset_,
                              speaker::decode_normalised(data_.speaker(), normalised),
                              metrics::upper_body_joints());
}

template <class Predict>
ValidationL1 Trainer::measure(Predict predict) const {
  ClipSums sums{config_};
  const std::vector<speaker::Clip>& clips = data_.clips();
  for (size_t i = 0; i < clips.size(); ++i) {
    if (!clips[i].validation || clips[i].frames == 0) continue;
    const std::vector<float> y = predict(i);
    if (y.empty()) continue;
    if (y.size() != clips[i].params.size())
      throw std::logic_error("validation: a prediction of another size than its clip");
    sums.add(y, clips[i].params, joints(y), target_joints_[i]);
  }
  return sums.mean();
}

ValidationL1 Trainer::validate() {
  metrics::SeamSamples seams;
  if (!validator_) validator_ = std::make_unique<Generator>(device_, *generator_, g_store_);
  const uint32_t face = config_.face(), outputs = config_.outputs();
  ValidationL1 v = measure([&](size_t i) {
    const speaker::Clip& clip = data_.clips()[i];
    const std::span<const float> initial_pose(clip.params.data() + face, config_.pose());
    Generated g = validator_->run(clip.features, uint32_t(clip.frames), initial_pose);
    if (g.channels != outputs) throw std::logic_error("validation: generated channels differ");
    // The seams are where the generator began its windows after the first.
    const std::vector<int> starts(g.window_starts.begin() + 1, g.window_starts.end());
    seams.append(metrics::seam_samples(g.values, int(outputs), starts));
    return std::move(g.values);
  });
  if (!seams.seam_change.empty()) {
    const metrics::SeamContinuity c = metrics::seam_continuity(seams);
    v.seams = c.seams;
    v.seams_visible = c.visible;
  }
  return v;
}

ValidationL1 Trainer::mean_pose_baseline() const {
  return measure(
      [&](size_t i) { return std::vector<float>(data_.clips()[i].params.size(), 0.0f); });
}

ValidationL1 Trainer::other_clip_baseline() const {
  const std::vector<speaker::Clip>& clips = data_.clips();
  if (clips.size() < 2) return {};
  const size_t width = config_.outputs();
  return measure([&](size_t i) {
    const speaker::Clip& clip = clips[i];
    const speaker::Clip& other = clips[(i + 1) % clips.size()];
    if (other.frames == 0) return std::vector<float>{};
    std::vector<float> tiled(clip.params.size());
    for (size_t t = 0; t < size_t(clip.frames); ++t)
      std::copy_n(other.params.begin() + long((t % size_t(other.frames)) * width), width,
                  tiled.begin() + long(t * width));
    return tiled;
  });
}

void Trainer::save(const std::filesystem::path& path) const {
  CheckpointParts parts;
  parts.generator = &g_store_;
  parts.discriminator = options_.gan ? &d_store_ : nullptr;
  parts.generator_optimizer = step_->generator_state();
  parts.discriminator_optimizer = step_->discriminator_state();
  // Each BatchNorm counts its training forwards: the generator runs twice a step (paired
  // and unpaired), the discriminator three times (the generator's pass, real, fake).
  parts.generator_batches = 2 * steps_;
  parts.discriminator_batches = 3 * steps_;
  nlohmann::json poses = nlohmann::json::array();
  const auto& windows = data_.training_windows();
  const uint32_t frames = config_.frames, outputs = config_.outputs(), face = config_.face();
  std::vector<float> features(size_t(frames) * config_.features), params(size_t(outputs) * frames);
  for (size_t k = 0; k < std::min(kInitialPoses, windows.size()); ++k) {
    const WindowStart& w = windows[k * windows.size() / std::min(kInitialPoses, windows.size())];
    data_.fill_batch(std::span<const WindowStart>(&w, 1), features, params);
    std::vector<float> pose(config_.pose());
    for (uint32_t c = 0; c < config_.pose(); ++c) pose[c] = params[size_t(face + c) * frames];
    poses.push_back(pose);
  }
  parts.metadata = {{"vkgesture.config", options_.to_json()},
                    {"vkgesture.speaker", data_.speaker().to_json()},
                    {"vkgesture.step", std::to_string(steps_)},
                    {"vkgesture.initial_poses", poses.dump()}};
  write_checkpoint(path, parts);
}

void Trainer::resume(const io::SafeTensors& file, const std::string& where) {
  Audio2GesturesConfig saved = weights_config(file, where);
  if (saved.width != config_.width || saved.translation != config_.translation)
    throw InputError(where + ": the checkpoint is of a network of width " +
                     std::to_string(saved.width) + (saved.translation ? " with" : " without") +
                     " translation, this run trains width " + std::to_string(config_.width) +
                     (config_.translation ? " with" : " without") + " translation");
  load_generator_weights(file, g_store_, where);
  OptimizerState g, d;
  if (!read_optimizer_state(file, "generator", g_store_.registry().trainable_floats(), g, where))
    throw InputError(where + ": no optimizer state to resume from (optim.generator.*)");
  if (options_.gan) {
    std::vector<float> flat(d_store_.registry().total_floats());
    d_store_.registry().from_safetensors(file, "disc.", flat, where);
    d_store_.upload(flat);
    if (!read_optimizer_state(file, "discriminator", d_store_.registry().trainable_floats(), d,
                              where))
      throw InputError(where + ": no discriminator optimizer state (optim.discriminator.*)");
  }
  // The step picks the batch buffer (steps_ % 2) and the batches drawn next, so it is a plain
  // count that agrees with Adam's.
  const int64_t value = checkpoint_step(file, where);
  if (value != g.step)
    throw InputError(where + ": __metadata__ 'vkgesture.step' is " + std::to_string(value) +
                     " but optim.generator.step is " + std::to_string(g.step) +
                     "; expected the same step count");
  step_->restore(g, d);
  steps_ = value;
  prepared_ = -1;
}

namespace {

// How far a liveliness is from the motion's own (1), by ratio.
double off_liveliness(const ValidationL1& v) {
  return v.liveliness > 0 ? std::abs(std::log(v.liveliness)) : HUGE_VAL;
}

}  // namespace

// 3: wanted, 2: lively with a visible seam, 1: smooth, 0: none of these (or further off
// than another clip's motion).
int BestCheckpoint::rank(const ValidationL1& v) const {
  if (v.mean() > baseline_) return 0;
  return v.wanted() ? 3 : v.lively() ? 2 : v.smooth() ? 1 : 0;
}

// Within a rank: liveliness nearer the motion's among the wanted and among the smooth; among
// the lively with seams, fewer visible seams, then lower L1; lower L1 among the rest.
bool BestCheckpoint::better(const ValidationL1& a, const ValidationL1& b) const {
  const int r = rank(a), r_b = rank(b);
  if (r != r_b) return r > r_b;
  if (r == 2 && a.seams_visible != b.seams_visible) return a.seams_visible < b.seams_visible;
  return r == 3 || r == 1 ? off_liveliness(a) < off_liveliness(b) : a.mean() < b.mean();
}

bool BestCheckpoint::offer(const ValidationL1& v, int64_t step) {
  if (v.clips == 0 || (step_ >= 0 && !better(v, best_))) return false;
  step_ = step;
  best_ = v;
  return true;
}

uint64_t Trainer::device_bytes() const {
  return step_->device_bytes();
}

}  // namespace vkg::gesture
