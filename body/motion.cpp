#include "body/motion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "body/beat2_motion.h"
#include "io/error.h"
#include "io/npz.h"

namespace vkg::body {
namespace {

// Magnitudes beyond these are not motions but mistakes, and they turn into Inf/NaN once
// rotations and blend shapes are evaluated in float32 on the GPU.
constexpr double kMaxRotation = 1e3;     // radians of axis-angle
constexpr double kMaxTranslation = 1e4;  // metres
constexpr double kMaxCoefficient = 1e3;  // betas and expression coefficients

[[noreturn]] void fail_motion(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

// Float dtype, finite, and no magnitude above `max_magnitude`.
std::vector<double> checked_floats(const io::Array& array, const std::string& where,
                                   double max_magnitude) {
  if (array.dtype.size() < 2 || array.dtype[1] != 'f')
    fail_motion(where, "expected float32 or float64, got dtype '" + array.dtype + "'");
  std::vector<double> values = io::to_double(array, where);
  io::require_finite(values, where);
  for (size_t i = 0; i < values.size(); ++i)
    if (std::abs(values[i]) > max_magnitude)
      fail_motion(where, "element " + std::to_string(i) + " = " + std::to_string(values[i]) +
                             " is out of range (|value| <= " + std::to_string(max_magnitude) + ")");
  return values;
}

std::vector<double> read_motion_floats(const io::NpzReader& npz, const std::string& key,
                                       const std::vector<size_t>& shape, double max_magnitude,
                                       io::Array* array_out) {
  io::Array array = npz.read(key);
  io::require_shape(array, shape, npz.where(key));
  std::vector<double> values = checked_floats(array, npz.where(key), max_magnitude);
  *array_out = std::move(array);
  return values;
}

std::string read_text(const io::NpzReader& npz, const std::string& key,
                      const std::vector<std::string>& allowed, const std::string& fallback) {
  if (!npz.contains(key)) return fallback;
  std::string text = io::to_string_value(npz.read(key), npz.where(key));
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), text) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail_motion(npz.where(key), "'" + text + "' is not one of " + list);
  }
  return text;
}

void require_count(const io::NpzReader& npz, const std::string& key, size_t got, int minimum,
                   const std::string& unit) {
  if (got < size_t(std::max(minimum, 0)))
    fail_motion(npz.where(key), "expected at least " + std::to_string(minimum) + " " + unit +
                                    ", got " + std::to_string(got));
}

// A `model` key holding BEAT2's 'smplx2020'; any other `model` member (a number, a pickled
// object) is someone else's key and ignored, as before.
bool is_beat2_file(const io::NpzReader& npz) {
  if (!npz.contains("model")) return false;
  try {
    const io::NpyHeader header = npz.header("model");
    if (header.dtype.size() < 2 || (header.dtype[1] != 'U' && header.dtype[1] != 'S')) return false;
    return io::to_string_value(npz.read("model"), npz.where("model")) == kBeat2ModelName;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace

const char* hand_convention_name(HandConvention convention) {
  return convention == HandConvention::Absolute ? "absolute" : "relative";
}

HandConvention parse_hand_convention(const std::string& text, const std::string& where) {
  if (text == "absolute") return HandConvention::Absolute;
  if (text == "relative") return HandConvention::Relative;
  fail_motion(where, "'" + text + "' is not a hand convention (absolute or relative)");
}

FrameParams<double> Motion::frame(const Model& model, int t) const {
  if (t < 0 || t >= frames)
    throw std::out_of_range("motion frame " + std::to_string(t) + " of " + std::to_string(frames));
  FrameParams<double> p = FrameParams<double>::zero(model);
  set_full_pose(std::span<const double>(poses.data() + size_t(t) * kFullPose, kFullPose), p);
  if (hands == HandConvention::Relative) {
    for (int i = 0; i < kHandPose; ++i) {
      p.left_hand[i] += model.hand_mean[int(Side::Left)][i];
      p.right_hand[i] += model.hand_mean[int(Side::Right)][i];
    }
  }
  for (int c = 0; c < 3; ++c) p.translation[c] = translation[3 * size_t(t) + c];
  for (int l = 0; l < model.num_betas && l < int(betas.size()); ++l) p.betas[l] = betas[l];
  const int E = expression_count();
  for (int l = 0; l < model.num_expression && l < E; ++l)
    p.expression[l] = expressions[size_t(t) * E + l];
  return p;
}

Motion read_motion(const std::filesystem::path& path, const MotionReadOptions& options) {
  io::NpzReader npz(path);
  Motion m;
  io::Array array;
  m.poses = read_motion_floats(npz, "poses", {io::kAny, size_t(kFullPose)}, kMaxRotation, &array);
  if (array.shape[0] == 0) fail_motion(npz.where("poses"), "has no frames");
  if (array.shape[0] > size_t(std::numeric_limits<int>::max()))
    fail_motion(npz.where("poses"), "has more frames than can be counted");
  m.frames = static_cast<int>(array.shape[0]);
  const size_t T = size_t(m.frames);
  m.translation = read_motion_floats(npz, "trans", {T, 3}, kMaxTranslation, &array);

  io::Array betas = npz.read("betas");
  if (betas.shape.size() != 1 && !(betas.shape.size() == 2 && betas.shape[0] == 1))
    fail_motion(npz.where("betas"),
                "expected shape [N] or [1, N], got " + io::shape_string(betas.shape));
  m.betas = checked_floats(betas, npz.where("betas"), kMaxCoefficient);
  require_count(npz, "betas", m.betas.size(), options.min_betas, "values");

  if (npz.contains("expressions")) {
    m.expressions = read_motion_floats(npz, "expressions", {T, io::kAny}, kMaxCoefficient, &array);
    require_count(npz, "expressions", array.shape[1], options.min_expression,
                  "coefficients per frame");
  } else {
    m.expressions.assign(T * size_t(std::max(options.min_expression, 10)), 0.0);
  }
  if (npz.contains("mocap_frame_rate")) {
    // A float, or an integer as BEAT2/EMAGE write it (NumPy's int64 of a Python 30).
    io::Array rate = npz.read("mocap_frame_rate");
    const std::string where = npz.where("mocap_frame_rate");
    io::require_shape(rate, {}, where);
    const bool integer = rate.dtype.size() >= 2 && (rate.dtype[1] == 'i' || rate.dtype[1] == 'u');
    const double value =
        integer ? io::to_double(rate, where)[0] : checked_floats(rate, where, 1e6)[0];
    if (!(value > 0 && value <= 1e6)) fail_motion(where, "must be in (0, 1e6] frames per second");
    m.frame_rate = value;
  }
  m.gender = read_text(npz, "gender", {"neutral", "male", "female"}, "neutral");
  m.surface_model_type = read_text(npz, "surface_model_type", {}, "smplx");
  if (m.surface_model_type != "smplx")
    fail_motion(npz.where("surface_model_type"),
                "'" + m.surface_model_type + "' motions are not SMPL-X motions (expected 'smplx')");
  m.origin = read_text(npz, "origin", {"generated", "fitted", "synthetic"}, "");
  std::optional<HandConvention> stored;
  if (npz.contains("hands_convention"))
    stored = parse_hand_convention(read_text(npz, "hands_convention", {}, ""),
                                   npz.where("hands_convention"));
  if (stored && options.hands && *stored != *options.hands)
    fail_motion(npz.where("hands_convention"),
                std::string("the file says '") + hand_convention_name(*stored) +
                    "', the reader was asked for '" + hand_convention_name(*options.hands) + "'");
  // BEAT2's files (EMAGE's `model` 'smplx2020' key, no hands_convention) hold hands relative
  // to the mean hand, as their code reads them.
  const bool beat2 = is_beat2_file(npz);
  m.hands =
      stored ? *stored
             : options.hands.value_or(beat2 ? HandConvention::Relative : HandConvention::Absolute);
  return m;
}

Motion read_motion(const std::filesystem::path& path, int min_betas, int min_expression) {
  MotionReadOptions options;
  options.min_betas = min_betas;
  options.min_expression = min_expression;
  return read_motion(path, options);
}

void write_motion(const std::filesystem::path& path, const Motion& m) {
  const size_t T = size_t(m.frames);
  auto f32 = [](const std::vector<double>& v, std::vector<size_t> shape) {
    std::vector<float> f(v.begin(), v.end());
    return io::make_array(std::span<const float>(f), std::move(shape));
  };
  std::vector<double> rate = {m.frame_rate};
  std::vector<std::pair<std::string, io::Array>> members = {
      {"poses", f32(m.poses, {T, size_t(kFullPose)})},
      {"trans", f32(m.translation, {T, 3})},
      {"betas", f32(m.betas, {m.betas.size()})},
      {"expressions", f32(m.expressions, {T, size_t(m.expression_count())})},
      {"mocap_frame_rate", io::make_array(std::span<const double>(rate), {})},
      {"gender", io::make_string(m.gender)},
      {"surface_model_type", io::make_string(m.surface_model_type)},
      {"hands_convention", io::make_string(hand_convention_name(m.hands))}};
  if (!m.origin.empty()) members.push_back({"origin", io::make_string(m.origin)});
  io::write_npz(path, members);
}

void make_hands_absolute(Motion& motion, const Model& model) {
  if (motion.hands == HandConvention::Absolute) return;
  constexpr int kLeftHandStart = 3 * 25;  // joints 25..39, then 40..54
  for (size_t t = 0; t < size_t(motion.frames); ++t) {
    double* row = motion.poses.data() + t * kFullPose;
    for (int i = 0; i < kHandPose; ++i) {
      row[kLeftHandStart + i] += model.hand_mean[int(Side::Left)][i];
      row[kLeftHandStart + kHandPose + i] += model.hand_mean[int(Side::Right)][i];
    }
  }
  motion.hands = HandConvention::Absolute;
}

CoefficientChoice choose_coefficients(const ShapeColumns& model_columns, const Motion& motion,
                                      int requested_betas, int requested_expression) {
  CoefficientChoice choice;
  auto pick = [&](int requested, int in_model, int in_motion, const char* what,
                  const char* option) {
    if (requested > in_model)
      throw InputError(std::string(option) + " " + std::to_string(requested) +
                       ": the model file has only " + std::to_string(in_model) + " " + what +
                       " columns");
    int used = requested >= 0 ? requested : std::min(in_model, in_motion);
    if (in_motion > used)
      choice.notes.push_back("the motion has " + std::to_string(in_motion) + " " + what +
                             " coefficients; using " + std::to_string(used) + " (" +
                             (requested >= 0 ? std::string(option)
                                             : "the model file has " + std::to_string(in_model)) +
                             "), dropping " + std::to_string(in_motion - used));
    return used;
  };
  choice.betas =
      pick(requested_betas, model_columns.betas, int(motion.betas.size()), "shape", "--num-betas");
  choice.expression = pick(requested_expression, model_columns.expression,
                           motion.expression_count(), "expression", "--num-expressions");
  return choice;
}

}  // namespace vkg::body
