// The BVH of a 2-frame motion, parsed back: the hierarchy (names, offsets, channels, end
// sites), the frame header, and the values, which rebuild SMPL-X's posed joints turned y-up.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "body/joint_map.h"
#include "body/lbs.h"
#include "fitting/synthetic_keypoints.h"
#include "interchange/bvh.h"
#include "tests/body/procedural_fixture.h"
#include "tests/interchange/matrices.h"

namespace vkg::interchange {
namespace {

struct Joint {
  std::string name;
  int parent = -1;
  std::array<double, 3> offset{};
  std::vector<std::string> channels;
};

struct Parsed {
  std::vector<Joint> joints;  // in file order
  int end_sites = 0, frames = -1;
  double frame_time = 0;
  std::vector<std::vector<double>> values;
};

Parsed parse(const std::string& text) {
  std::istringstream in(text);
  Parsed p;
  std::vector<int> stack;  // joint index per open brace, -1 for an end site
  std::string word;
  bool end_site = false;
  in >> word;
  EXPECT_EQ(word, "HIERARCHY");
  while (in >> word && word != "MOTION") {
    if (word == "ROOT" || word == "JOINT") {
      Joint j;
      in >> j.name;
      for (auto it = stack.rbegin(); it != stack.rend(); ++it)
        if (*it >= 0) {
          j.parent = *it;
          break;
        }
      p.joints.push_back(j);
      end_site = false;
    } else if (word == "End") {
      in >> word;
      EXPECT_EQ(word, "Site");
      end_site = true;
      ++p.end_sites;
    } else if (word == "{") {
      stack.push_back(end_site ? -1 : int(p.joints.size()) - 1);
    } else if (word == "}") {
      stack.pop_back();
      end_site = false;
    } else if (word == "OFFSET") {
      std::array<double, 3> o;
      in >> o[0] >> o[1] >> o[2];
      if (stack.back() >= 0) p.joints[size_t(stack.back())].offset = o;
    } else if (word == "CHANNELS") {
      int n;
      in >> n;
      for (int i = 0; i < n; ++i) {
        in >> word;
        p.joints.back().channels.push_back(word);
      }
    } else {
      ADD_FAILURE() << "unexpected word " << word;
      break;
    }
  }
  EXPECT_TRUE(stack.empty());
  in >> word >> p.frames;
  EXPECT_EQ(word, "Frames:");
  in >> word >> word >> p.frame_time;
  EXPECT_EQ(word, "Time:");
  size_t per_frame = 0;
  for (const Joint& j : p.joints) per_frame += j.channels.size();
  for (int t = 0; t < p.frames; ++t) {
    std::vector<double> row(per_frame);
    for (double& v : row) in >> v;
    p.values.push_back(row);
  }
  EXPECT_FALSE(in.fail());
  in >> word;
  EXPECT_TRUE(in.eof()) << "more values than frames";
  return p;
}

using M = Matrix3;
using test::product;
M axis(char which, double degrees) {
  return test::rotation_about(which, degrees * std::numbers::pi / 180);
}

TEST(Bvh, TwoFramesParseBackToTheSkeletonAndTheMotion) {
  const body::Model& model = testing_support::procedural_model();
  const body::Motion motion = fitting::speaking_motion(model, 2, 9);
  const Rig rig = make_rig(model, motion);
  const Animation a = make_animation(rig, model, motion, Axes::Camera);
  std::ostringstream out;
  write_bvh(out, rig, a);
  const Parsed p = parse(out.str());

  ASSERT_EQ(p.joints.size(), size_t(body::kJoints));
  EXPECT_EQ(p.frames, 2);
  EXPECT_NEAR(p.frame_time, 1.0 / 30, 1e-9);
  // Leaves: 2 feet, jaw, 2 eyes, 10 fingertips.
  EXPECT_EQ(p.end_sites, 15);
  std::map<std::string, int> index;
  for (int j = 0; j < body::kJoints; ++j) index[body::kSmplxJointNames[size_t(j)]] = j;
  EXPECT_EQ(p.joints[0].name, "pelvis");
  EXPECT_EQ(p.joints[0].channels,
            (std::vector<std::string>{"Xposition", "Yposition", "Zposition", "Zrotation",
                                      "Xrotation", "Yrotation"}));
  for (const Joint& j : p.joints) {
    ASSERT_TRUE(index.count(j.name)) << j.name;
    const int smplx = index[j.name];
    if (j.parent >= 0) {
      EXPECT_EQ(index[p.joints[size_t(j.parent)].name], rig.parents[size_t(smplx)]) << j.name;
      const auto rest = rest_offset(rig, smplx);
      for (size_t c = 0; c < 3; ++c) EXPECT_NEAR(j.offset[c], rest[c], 1e-6) << j.name;
    }
    const auto& ch = j.channels;
    ASSERT_TRUE(ch.size() == 3 || ch.size() == 6) << j.name;
    EXPECT_EQ(std::vector<std::string>(ch.end() - 3, ch.end()),
              (std::vector<std::string>{"Zrotation", "Xrotation", "Yrotation"}));
  }

  // world = parent · translate(offset or position channels) · Rz Rx Ry.
  for (int t = 0; t < 2; ++t) {
    const auto posed = body::lbs(model, motion.frame(model, t));
    std::vector<M> rotation(p.joints.size());
    std::vector<std::array<double, 3>> position(p.joints.size());
    size_t at = 0;
    for (size_t i = 0; i < p.joints.size(); ++i) {
      const Joint& j = p.joints[i];
      std::array<double, 3> offset = j.offset;
      if (j.channels.size() == 6)
        for (size_t c = 0; c < 3; ++c) offset[c] = p.values[size_t(t)][at++];
      const double z = p.values[size_t(t)][at], x = p.values[size_t(t)][at + 1],
                   y = p.values[size_t(t)][at + 2];
      at += 3;
      const M local = product(product(axis('Z', z), axis('X', x)), axis('Y', y));
      if (j.parent < 0) {
        rotation[i] = local;
        position[i] = offset;
      } else {
        const M& R = rotation[size_t(j.parent)];
        rotation[i] = product(R, local);
        for (size_t r = 0; r < 3; ++r) {
          position[i][r] = position[size_t(j.parent)][r];
          for (size_t c = 0; c < 3; ++c) position[i][r] += R[3 * r + c] * offset[c];
        }
      }
      const size_t s = size_t(index[j.name]);
      const auto expected = to_export_axes(
          Axes::Camera, {posed.joints[3 * s], posed.joints[3 * s + 1], posed.joints[3 * s + 2]});
      for (size_t c = 0; c < 3; ++c)
        EXPECT_NEAR(position[i][c], expected[c], 2e-5) << j.name << " frame " << t;
    }
  }
}

}  // namespace
}  // namespace vkg::interchange
