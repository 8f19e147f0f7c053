// Face MSE and LVD: the fast face vertices against the full skinning, and the two metrics on
// hand-made differences between motions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>

#include "body/lbs.h"
#include "metrics/face_vertices.h"
#include "tests/body/procedural_fixture.h"
#include "tests/speaker/clip_maker.h"

namespace vkg::metrics {
namespace {

using testing_support::procedural_model;

constexpr int kJawPose = 66;  // the jaw's axis-angle in a `poses` row

// A clip whose whole pose is set: a turned root, and body, hands and translation moving.
body::Motion moving_clip(int frames, uint32_t seed = 1) {
  speaker::testing::ClipSpec spec;
  spec.frames = frames;
  spec.seed = seed;
  spec.standing = true;
  return speaker::testing::smooth_motion(procedural_model(), spec);
}

double* jaw(body::Motion& m, int t) {
  return m.poses.data() + size_t(t) * body::kFullPose + kJawPose;
}

// The face is found from the model's arrays alone: a part of the mesh that holds the
// corners of every face-landmark triangle (brows, eyes, nose, mouth).
TEST(FaceVertices, FindTheFaceOfTheProceduralModel) {
  const body::Model& model = procedural_model();
  const FaceModel face(model, moving_clip(1).betas);
  std::cout << "face vertices: " << face.count() << " of " << model.num_vertices << "\n";
  EXPECT_GT(face.count(), 100);
  EXPECT_LT(face.count(), model.num_vertices / 2);
  EXPECT_TRUE(std::is_sorted(face.vertices().begin(), face.vertices().end()));
  for (uint32_t f : model.landmark_faces)
    for (int q = 0; q < 3; ++q)
      EXPECT_TRUE(std::binary_search(face.vertices().begin(), face.vertices().end(),
                                     int(model.faces[3 * size_t(f) + q])))
          << "landmark face " << f;
}

TEST(FaceVertices, EqualTheFullSkinningOfExpressionJawAndBetas) {
  const body::Model& model = procedural_model();
  body::Motion m = moving_clip(6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int t = 0; t < m.frames; ++t) {
    for (int c = 0; c < 3; ++c) jaw(m, t)[c] = 0.4 * unit(rng);
    for (int e = 0; e < m.expression_count(); ++e)
      m.expressions[size_t(t) * m.expression_count() + e] = 2 * unit(rng);
  }
  const FaceModel face(model, m.betas);
  const std::vector<double> fast = face.positions(m, 0, m.frames);

  const std::vector<double> rest =
      body::lbs(model, body::FrameParams<double>::zero(model)).vertices;
  double largest_move = 0;
  for (int t = 0; t < m.frames; ++t) {
    body::FrameParams<double> p = body::FrameParams<double>::zero(model);
    const body::FrameParams<double> full = m.frame(model, t);
    p.betas = full.betas;
    p.expression = full.expression;
    p.jaw = full.jaw;
    const std::vector<double> skinned = body::lbs(model, p).vertices;
    for (int i = 0; i < face.count(); ++i)
      for (int c = 0; c < 3; ++c) {
        const size_t row = 3 * size_t(face.vertices()[i]) + c;
        ASSERT_NEAR(fast[(size_t(t) * face.count() + i) * 3 + c], skinned[row], 1e-9)
            << "frame " << t << " vertex " << face.vertices()[i];
        largest_move = std::max(largest_move, std::abs(skinned[row] - rest[row]));
      }
  }
  EXPECT_GT(largest_move, 0.005);  // the frames do move the face
}

TEST(FaceErrors, IdenticalMotionsScoreZero) {
  const body::Motion m = moving_clip(100);
  const FaceModel face(procedural_model(), m.betas);
  const FaceErrorSums sums = face_error_sums(face, m, m);
  EXPECT_EQ(sums.mse(), 0);
  EXPECT_EQ(sums.lvd(), 0);
  EXPECT_EQ(sums.vertex_frames, 100LL * face.count());
  EXPECT_EQ(sums.vertex_steps, 99LL * face.count());
}

// With the jaw at rest an expression offset a on coefficient e moves every face vertex by
// a shapedirs[:, e], so the MSE is a^2 times that column's mean squared norm over the face.
TEST(FaceErrors, ExpressionOffsetGivesItsDirectionsMeanSquaredNorm) {
  const body::Model& model = procedural_model();
  body::Motion ref = moving_clip(70);
  for (int t = 0; t < ref.frames; ++t) std::fill(jaw(ref, t), jaw(ref, t) + 3, 0.0);
  const int e = 3;
  const double a = 0.5;
  body::Motion gen = ref;
  for (int t = 0; t < gen.frames; ++t) gen.expressions[size_t(t) * gen.expression_count() + e] += a;

  const FaceModel face(model, ref.betas);
  double norms = 0;
  const int L = model.num_shape_coefficients();
  for (int v : face.vertices())
    for (int c = 0; c < 3; ++c) {
      const double d = model.shapedirs[(3 * size_t(v) + c) * L + model.num_betas + e];
      norms += d * d;
    }
  const double expected = a * a * norms / face.count();
  const FaceErrorSums sums = face_error_sums(face, ref, gen);
  EXPECT_NEAR(sums.mse(), expected, 1e-6 * expected);
  EXPECT_GT(expected, 1e-8);
}

TEST(FaceErrors, IgnoreBodyPoseHandsEyesAndTranslation) {
  body::Motion ref = moving_clip(80, 1);
  const body::Motion other = moving_clip(80, 2);
  body::Motion gen = other;  // all but the jaw and the expressions from another clip
  for (int t = 0; t < gen.frames; ++t) {
    std::copy(jaw(ref, t), jaw(ref, t) + 3, jaw(gen, t));
    double* pose = gen.poses.data() + size_t(t) * body::kFullPose;
    pose[0] += 0.3;                        // global orientation (the same in both clips)
    std::fill(pose + 69, pose + 75, 0.2);  // eyes
  }
  gen.expressions = ref.expressions;
  const FaceModel face(procedural_model(), ref.betas);
  const FaceErrorSums sums = face_error_sums(face, ref, gen);
  EXPECT_EQ(sums.mse(), 0);
  EXPECT_EQ(sums.lvd(), 0);
  EXPECT_GT(face_error_sums(face, ref, other).mse(), 0);  // the face of the other clip differs
}

// A steady difference shows in MSE only; the same jaw difference alternating in sign every
// frame, about as large an MSE, is jitter, and LVD shows it.
TEST(FaceErrors, LvdSeesJitterNotSteadyOffsets) {
  body::Motion ref = moving_clip(90);
  for (int t = 0; t < ref.frames; ++t) {
    jaw(ref, t)[0] = 0.2;  // a still, open jaw: offsets of the expression stay offsets
    jaw(ref, t)[1] = jaw(ref, t)[2] = 0;
  }
  const FaceModel face(procedural_model(), ref.betas);

  body::Motion offset = ref;
  for (double& x : offset.expressions) x += 0.3;
  const FaceErrorSums steady = face_error_sums(face, ref, offset);
  EXPECT_GT(steady.mse(), 1e-8);
  EXPECT_LT(steady.lvd(), 1e-12);

  body::Motion opened = ref, jittered = ref;
  for (int t = 0; t < ref.frames; ++t) {
    jaw(opened, t)[0] += 0.05;
    jaw(jittered, t)[0] += t % 2 ? 0.05 : -0.05;
  }
  const FaceErrorSums open = face_error_sums(face, ref, opened);
  const FaceErrorSums jitter = face_error_sums(face, ref, jittered);
  std::cout << "steady expression: mse " << steady.mse() << " lvd " << steady.lvd()
            << "; steady jaw: mse " << open.mse() << " lvd " << open.lvd() << "; jittered jaw: mse "
            << jitter.mse() << " lvd " << jitter.lvd() << "\n";
  EXPECT_GT(jitter.mse(), 0.5 * open.mse());
  EXPECT_LT(jitter.mse(), 2 * open.mse());
  EXPECT_GT(jitter.lvd(), 100 * open.lvd());
}

// Sums computed a chunk of frames at a time, velocities across the chunk boundaries
// included, equal sums over all frames at once.
TEST(FaceErrors, ChunkedSumsEqualSumsOverTheWholeClip) {
  const body::Motion ref = moving_clip(150, 1), gen = moving_clip(150, 3);
  const FaceModel face(procedural_model(), ref.betas);
  const std::vector<double> r = face.positions(ref, 0, ref.frames);
  const std::vector<double> g = face.positions(gen, 0, gen.frames);
  const size_t values = 3 * size_t(face.count());
  double squared = 0, velocity = 0;
  for (size_t k = 0; k < r.size(); ++k) {
    squared += (g[k] - r[k]) * (g[k] - r[k]);
    if (k >= values) velocity += std::abs((g[k] - g[k - values]) - (r[k] - r[k - values]));
  }
  const FaceErrorSums sums = face_error_sums(face, ref, gen);
  EXPECT_NEAR(sums.squared, squared, 1e-9 * squared);
  EXPECT_NEAR(sums.velocity, velocity, 1e-9 * velocity);
  EXPECT_NEAR(sums.mse(), squared / (150.0 * face.count()), 1e-9 * sums.mse());
  EXPECT_NEAR(sums.lvd(), velocity / (149.0 * face.count()), 1e-9 * sums.lvd());

  FaceErrorSums pooled = sums;
  pooled.add(sums);
  EXPECT_DOUBLE_EQ(pooled.mse(), sums.mse());
  EXPECT_EQ(pooled.vertex_steps, 2 * sums.vertex_steps);
}

TEST(FaceErrors, NeedEqualLengths) {
  const body::Motion m = moving_clip(10);
  const FaceModel face(procedural_model(), m.betas);
  EXPECT_THROW(face_error_sums(face, m, moving_clip(11)), std::invalid_argument);
}

}  // namespace
}  // namespace vkg::metrics
