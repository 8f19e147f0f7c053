// The dataset: clips -> normalised parameter windows and back.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "audio/feature_track.h"
#include "body/lbs.h"
#include "io/npy.h"
#include "speaker/dataset.h"
#include "speaker/motion_vector.h"
#include "tests/body/procedural_fixture.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::speaker {
namespace {

using testing::ClipSpec;
using testing_support::procedural_model;

std::filesystem::path speaker_folder(const std::string& name, int clips, ClipSpec spec) {
  auto dir = testing::fresh_dir(name);
  for (int i = 0; i < clips; ++i) {
    spec.seed = uint32_t(100 + i);
    spec.frames = 200 + 37 * i;
    testing::write_clip(dir, "clip" + std::to_string(i), procedural_model(), spec);
  }
  return dir;
}

const RawClip& raw_clip(const std::vector<RawClip>& clips, const std::string& name) {
  for (const RawClip& c : clips)
    if (c.name == name) return c;
  throw std::runtime_error("no clip " + name);
}

std::vector<RawClip> read_folder(const std::filesystem::path& dir) {
  std::vector<RawClip> clips;
  for (const ClipFiles& f : find_clips(dir)) clips.push_back(read_clip(f));
  return clips;
}

TEST(Layout, FollowsDesignOrder) {
  ParameterLayout seated, standing{true};
  EXPECT_EQ(seated.size(), 69);
  EXPECT_EQ(seated.pose_size(), 59);
  EXPECT_EQ(seated.body_decoder_size(), 35);
  EXPECT_EQ(seated.left_hand(), 45);
  EXPECT_EQ(standing.size(), 72);
  EXPECT_EQ(standing.pose_size(), 62);
  EXPECT_EQ(standing.body_decoder_size(), 38);
  EXPECT_EQ(standing.translation(), 45);
  EXPECT_EQ(standing.right_hand(), 60);
}

TEST(Windows, StrideAndEndAlignedLast) {
  EXPECT_TRUE(window_starts(127, 32).empty());
  EXPECT_EQ(window_starts(128, 32), std::vector<int>({0}));
  EXPECT_EQ(window_starts(300, 64), std::vector<int>({0, 64, 128, 172}));
  EXPECT_EQ(window_starts(256, 64), std::vector<int>({0, 64, 128}));
}

TEST(BodyBasis, ReconstructionErrorIsTheDiscardedVariance) {
  // Unconstrained 63-dim motion: 32 components cannot hold it all, and the mean squared
  // residual over the fitted frames must equal the sum of the discarded eigenvalues.
  ClipSpec spec;
  spec.frames = 600;
  body::Motion m = testing::smooth_motion(procedural_model(), spec);
  std::vector<double> frames;
  for (int t = 0; t < m.frames; ++t)
    frames.insert(frames.end(), m.poses.begin() + t * 165 + 3, m.poses.begin() + t * 165 + 66);
  BodyBasis basis = fit_body_basis(frames, kBodyLatent);
  double residual = 0;
  std::vector<double> z(kBodyLatent), back(kBodyValues);
  for (int t = 0; t < m.frames; ++t) {
    std::span<const double> x(frames.data() + t * 63, 63);
    basis.encode(x, z);
    basis.decode(z, back);
    for (int i = 0; i < 63; ++i) residual += (back[i] - x[i]) * (back[i] - x[i]);
  }
  residual /= m.frames;
  const double discarded =
      std::accumulate(basis.variances.begin() + 32, basis.variances.end(), 0.0);
  EXPECT_NEAR(residual, discarded, 1e-9 + 1e-9 * discarded);
  EXPECT_GT(basis.variance_kept(), 0.5);
  EXPECT_LT(basis.variance_kept(), 1.0);
  for (size_t k = 1; k < basis.variances.size(); ++k)
    EXPECT_GE(basis.variances[k - 1], basis.variances[k]);
}

TEST(HandBasis, RoundTripIsExactWithAllComponents) {
  const body::Model& model = procedural_model();
  HandBasis all = HandBasis::from_model(model, 45);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int side = 0; side < 2; ++side) {
    std::vector<double> pose(45), coeffs(45), back(45);
    for (double& x : pose) x = u(rng);
    all.encode(body::Side(side), pose, coeffs);
    all.decode(body::Side(side), coeffs, back);
    for (int i = 0; i < 45; ++i) EXPECT_NEAR(back[i], pose[i], 1e-12) << i;
  }
}

TEST(HandBasis, TwelveComponentsRecoverTheirCoefficients) {
  const body::Model& model = procedural_model();
  HandBasis twelve = HandBasis::from_model(model, 12);
  std::vector<double> coeffs(12), back(12);
  for (int k = 0; k < 12; ++k) coeffs[k] = 0.1 * (k - 5);
  auto pose = body::hand_pose_from_pca<double>(model, body::Side::Right, coeffs, false);
  twelve.encode(body::Side::Right, pose, back);
  for (int k = 0; k < 12; ++k) EXPECT_NEAR(back[k], coeffs[k], 1e-12);
}

TEST(Dataset, EncodeDecodeReturnsTheMotionWithinPcaTruncation) {
  ClipSpec spec;
  spec.body_rank = 20;  // the speaker's body moves in 20 dimensions: 32 components hold it
  spec.hand_rank = 12;
  auto dir = speaker_folder("roundtrip", 3, spec);
  std::vector<RawClip> raw = read_folder(dir);
  Dataset d = Dataset::build(read_folder(dir), procedural_model(), {.validation_fraction = 0});
  EXPECT_NEAR(d.speaker().body.variance_kept(), 1.0, 1e-12);
  double worst = 0;
  for (const Clip& c : d.clips()) {
    body::Motion back = decode_normalised(d.speaker(), c.params);
    const body::Motion& m = raw_clip(raw, c.name).motion;
    ASSERT_EQ(back.frames, m.frames);
    for (size_t i = 0; i < m.poses.size(); ++i) {
      // Global orientation (compared as a rotation below) and eyes are speaker constants.
      if (i % 165 < 3 || (i % 165 >= 69 && i % 165 < 75)) continue;
      worst = std::max(worst, std::abs(back.poses[i] - m.poses[i]));
    }
    const auto R = body::rodrigues(back.poses.data()), R0 = body::rodrigues(m.poses.data());
    for (int e = 0; e < 9; ++e) EXPECT_NEAR(R[e], R0[e], 1e-7);  // rodrigues adds 1e-8
    for (size_t i = 0; i < m.expressions.size(); ++i)
      EXPECT_NEAR(back.expressions[i], m.expressions[i], 2e-6);
    for (size_t i = 0; i < m.translation.size(); ++i)
      EXPECT_NEAR(back.translation[i], m.translation[i], 1e-6);
    EXPECT_EQ(back.betas, m.betas);
    EXPECT_EQ(back.frame_rate, 30);
  }
  // float32 normalised parameters: a few 1e-7 of the pose scale.
  EXPECT_LT(worst, 5e-6);
  std::printf("encode -> decode in-span worst pose error: %.3g rad\n", worst);
}

TEST(Dataset, DecodedMotionWritesAFileTheReadersTake) {
  auto dir = speaker_folder("decoded", 1, ClipSpec{});
  Dataset d = Dataset::load(dir, procedural_model(), {.validation_fraction = 0});
  body::Motion back = decode_normalised(d.speaker(), d.clips()[0].params);
  const auto file = testing::fresh_dir("decoded_out") / "generated.npz";
  body::write_motion(file, back);
  body::Motion read = body::read_motion(file);
  EXPECT_EQ(read.frames, back.frames);
  EXPECT_EQ(read.frame_rate, 30);
  EXPECT_EQ(read.gender, "neutral");
  EXPECT_EQ(read.betas.size(), 10u);
  for (size_t i = 0; i < back.poses.size(); ++i)
    ASSERT_NEAR(read.poses[i], back.poses[i], 1e-6 * (1 + std::abs(back.poses[i])));
}

TEST(Dataset, UnconstrainedBodyLosesOnlyTheTruncatedVariance) {
  ClipSpec spec;  // body_rank 63: a 63-dim motion through a 32-dim basis
  auto dir = speaker_folder("truncation", 3, spec);
  std::vector<RawClip> raw = read_folder(dir);
  Dataset d = Dataset::build(read_folder(dir), procedural_model(), {.validation_fraction = 0});
  double squared = 0;
  long long frames = 0;
  for (const Clip& c : d.clips()) {
    body::Motion back = decode_normalised(d.speaker(), c.params);
    const body::Motion& m = raw_clip(raw, c.name).motion;
    for (int t = 0; t < m.frames; ++t)
      for (int i = 3; i < 66; ++i) {
        const double e = back.poses[t * 165 + i] - m.poses[t * 165 + i];
        squared += e * e;
      }
    frames += m.frames;
  }
  const auto& v = d.speaker().body.variances;
  const double discarded = std::accumulate(v.begin() + 32, v.end(), 0.0);
  EXPECT_NEAR(squared / double(frames), discarded, 1e-6 + 1e-3 * discarded);
  std::printf("unconstrained body: %.4f%% of the variance kept, RMS residual %.4g rad\n",
              100 * d.speaker().body.variance_kept(), std::sqrt(squared / double(frames) / 63));
}

TEST(Dataset, NormalisedChannelsHaveZeroMeanUnitStdOnTraining) {
  ClipSpec spec;
  spec.expressions = 10;
  auto dir = speaker_folder("stats", 5, spec);
  Dataset d = Dataset::load(dir, procedural_model(), {.validation_fraction = 0.2, .seed = 7});
  auto check = [&](auto member, int channels) {
    std::vector<double> sum(static_cast<size_t>(channels), 0.0), sq(sum);
    long long n = 0;
    for (const Clip& c : d.clips()) {
      if (c.validation) continue;
      const auto& v = c.*member;
      for (size_t i = 0; i < v.size(); ++i) {
        sum[i % channels] += v[i];
        sq[i % channels] += double(v[i]) * v[i];
      }
      n += c.frames;
    }
    for (int k = 0; k < channels; ++k) {
      const double mean = sum[k] / n, sd = std::sqrt(sq[k] / n - mean * mean);
      EXPECT_NEAR(mean, 0, 1e-5) << "channel " << k;
      EXPECT_NEAR(sd, 1, 1e-4) << "channel " << k;
    }
  };
  check(&Clip::params, d.parameters());
  check(&Clip::features, int(audio::kFeatureDims));
}

TEST(Dataset, ConstantChannelsAreOnlyCentred) {
  ClipSpec spec;
  spec.expressions = 0;  // no face motion at all
  auto dir = testing::fresh_dir("constant");
  std::vector<RawClip> clips;
  for (int i = 0; i < 2; ++i) {
    spec.seed = uint32_t(i + 1);
    RawClip c;
    c.name = "c" + std::to_string(i);
    c.motion = testing::smooth_motion(procedural_model(), spec);
    c.features.assign(size_t(spec.frames) * audio::kFeatureDims, 0.5);
    clips.push_back(std::move(c));
  }
  Dataset d = Dataset::build(clips, procedural_model(), {.validation_fraction = 0});
  for (int k = 0; k < kFaceParams; ++k) EXPECT_EQ(d.speaker().params.scale[k], 1.0);
  for (double s : d.speaker().features.scale) EXPECT_EQ(s, 1.0);
  for (float x : d.clips()[0].features) EXPECT_EQ(x, 0.0f);
}

TEST(Dataset, SplitIsByClipAndValidationNeverShapesTraining) {
  auto dir = speaker_folder("split", 6, ClipSpec{});
  DatasetOptions o{.stride = 16, .validation_fraction = 0.34, .seed = 11};
  Dataset d = Dataset::load(dir, procedural_model(), o);
  int held = 0;
  for (const Clip& c : d.clips()) held += c.validation;
  EXPECT_EQ(held, 2);
  for (const WindowStart& w : d.training_windows()) EXPECT_FALSE(d.clips()[w.clip].validation);
  for (const WindowStart& w : d.validation_windows()) EXPECT_TRUE(d.clips()[w.clip].validation);
  EXPECT_FALSE(d.validation_windows().empty());

  // Replacing a validation clip's motion by another must not change anything fitted.
  std::vector<RawClip> raw = read_folder(dir);
  for (RawClip& c : raw)
    for (const Clip& k : d.clips())
      if (k.name == c.name && k.validation)
        for (double& x : c.motion.poses) x *= 0.5;
  Dataset changed = Dataset::build(std::move(raw), procedural_model(), o);
  EXPECT_EQ(changed.speaker().to_json(), d.speaker().to_json());

  // Deterministic for a seed; another seed holds out other clips.
  Dataset again = Dataset::load(dir, procedural_model(), o);
  EXPECT_EQ(again.speaker().to_json(), d.speaker().to_json());
  for (size_t i = 0; i < d.clips().size(); ++i) {
    EXPECT_EQ(again.clips()[i].validation, d.clips()[i].validation);
    EXPECT_EQ(again.clips()[i].params, d.clips()[i].params);
  }
  bool differs = false;
  for (uint32_t seed = 12; seed < 20 && !differs; ++seed) {
    o.seed = seed;
    Dataset other = Dataset::load(dir, procedural_model(), o);
    for (size_t i = 0; i < d.clips().size(); ++i)
      differs |= other.clips()[i].validation != d.clips()[i].validation;
  }
  EXPECT_TRUE(differs);
}

TEST(Dataset, FillBatchLaysOutFeaturesTimeMajorAndParamsChannelMajor) {
  auto dir = speaker_folder("batch", 2, ClipSpec{});
  Dataset d = Dataset::load(dir, procedural_model(), {.stride = 50, .validation_fraction = 0});
  std::vector<WindowStart> w = {d.training_windows()[1], d.training_windows().back()};
  const size_t D = size_t(d.parameters());
  std::vector<float> features(2 * 128 * 29), params(2 * D * 128);
  d.fill_batch(w, features, params);
  for (size_t n = 0; n < 2; ++n) {
    const Clip& c = d.clips()[w[n].clip];
    for (size_t t : {size_t(0), size_t(77), size_t(127)}) {
      const size_t frame = size_t(w[n].start) + t;
      EXPECT_EQ(features[(n * 128 + t) * 29 + 28], c.features[frame * 29 + 28]);
      EXPECT_EQ(params[(n * D + 44) * 128 + t], c.params[frame * D + 44]);
    }
  }
  std::vector<float> small(10);
  EXPECT_THROW(d.fill_batch(w, small, params), std::invalid_argument);
}

TEST(Dataset, StandingSpeakerGetsTranslationChannels) {
  ClipSpec spec;
  spec.standing = true;
  auto dir = speaker_folder("standing", 2, spec);
  Dataset d = Dataset::load(dir, procedural_model(), {.validation_fraction = 0});
  EXPECT_TRUE(d.speaker().layout.standing);
  EXPECT_EQ(d.parameters(), 72);
  std::vector<RawClip> raw = read_folder(dir);
  body::Motion back = decode_normalised(d.speaker(), d.clips()[0].params);
  const body::Motion& m = raw_clip(raw, d.clips()[0].name).motion;
  for (size_t i = 0; i < m.translation.size(); ++i)
    EXPECT_NEAR(back.translation[i], m.translation[i], 1e-6);
  Dataset seated = Dataset::load(dir, procedural_model(),
                                 {.validation_fraction = 0, .posture = Posture::Seated});
  EXPECT_EQ(seated.parameters(), 69);
}

// A seated fit (`fit --posture seated`: knees at the seated prior's right angle) whose depth
// wanders by centimetres, as a fit from upper-body keypoints does, is a seated speaker.
TEST(Dataset, BentKneesAreSeatedWhateverTheTranslationDoes) {
  ClipSpec spec;
  spec.standing = true;
  std::vector<RawClip> clips = read_folder(speaker_folder("seated-fit", 2, spec));
  for (RawClip& c : clips)
    for (int t = 0; t < c.motion.frames; ++t)
      for (int joint : {4, 5}) {
        double* knee = c.motion.poses.data() + size_t(t) * body::kFullPose + 3 * size_t(joint);
        knee[0] = 1.5, knee[1] = 0, knee[2] = 0;
      }
  Dataset d = Dataset::build(clips, procedural_model(), {.validation_fraction = 0});
  EXPECT_FALSE(d.speaker().layout.standing);
  EXPECT_EQ(d.parameters(), 69);
}

TEST(Dataset, FeatureFileIsUsedWhenPresent) {
  auto dir = speaker_folder("npy", 1, ClipSpec{});
  std::vector<float> values(200 * 29);
  for (size_t i = 0; i < values.size(); ++i) values[i] = float(std::sin(0.01 * double(i)));
  io::write_npy(dir / "clip0.npy", io::make_array(std::span<const float>(values), {200, 29}));
  std::filesystem::remove(dir / "clip0.wav");
  std::vector<RawClip> raw = read_folder(dir);
  ASSERT_EQ(raw.size(), 1u);
  for (size_t i = 0; i < values.size(); ++i) ASSERT_EQ(raw[0].features[i], double(values[i]));
}

}  // namespace
}  // namespace vkg::speaker
