// Contact sheets (grid size, a body in every cell, a timestamp in each cell's corner) and
// trace maps (the traced joints' paths pass through their projected positions in every
// frame, over a keyframe render), on a motion that waves both arms.
#include "render/sheets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "body/lbs.h"
#include "body/motion.h"
#include "tests/body/procedural_fixture.h"
#include "tests/common/test_device.h"

namespace vkg::render {
namespace {

using testing_support::device;
using testing_support::procedural_model;

// 40 frames facing the camera: the left arm swings up and down, the right forearm bends.
body::Motion waving() {
  body::Motion m;
  m.frames = 40;
  m.poses.assign(size_t(m.frames) * 165, 0.0);
  for (int t = 0; t < m.frames; ++t) {
    double* p = &m.poses[size_t(t) * 165];
    p[0] = std::numbers::pi;  // facing the camera (fitting convention)
    double phase = 2 * std::numbers::pi * t / m.frames;
    p[3 * 16 + 2] = 0.8 * std::sin(phase);        // left shoulder about z
    p[3 * 19 + 1] = 0.6 + 0.6 * std::sin(phase);  // right elbow about y
  }
  m.translation.assign(size_t(m.frames) * 3, 0.0);
  for (int t = 0; t < m.frames; ++t) m.translation[size_t(t) * 3 + 2] = 12;
  m.betas.assign(10, 0.0);
  m.expressions.assign(size_t(m.frames) * 10, 0.0);
  return m;
}

const uint8_t* at(const Picture& p, int x, int y) {
  return reinterpret_cast<const uint8_t*>(&p.rgba[(size_t(y) * p.width + x) * 4]);
}

TEST(ContactSheet, EvenlySpacedFrames) {
  EXPECT_EQ(sheet_frames(40, 4), (std::vector<int>{0, 13, 26, 39}));
  EXPECT_EQ(sheet_frames(3, 12), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(sheet_frames(9, 1), (std::vector<int>{0}));
  EXPECT_THROW(sheet_frames(0, 4), std::invalid_argument);
}

TEST(ContactSheet, GridOfFramesWithTimestamps) {
  SheetOptions o;
  o.cell = 96;
  o.columns = 3;
  o.count = 5;
  Picture sheet = contact_sheet(device(), procedural_model(), waving(), o);
  ASSERT_EQ(sheet.width, 3u * 96);
  // 5 frames in rows of 3, and a band under them for the mark
  ASSERT_EQ(sheet.height, 2u * 96 + mark_height(2 * 96));
  ASSERT_GT(mark_height(2 * 96), 10u);
  for (int k = 0; k < 6; ++k) {
    int x0 = (k % 3) * 96, y0 = (k / 3) * 96;
    int body = 0, text = 0;
    for (int y = y0 + 30; y < y0 + 90; ++y)
      for (int x = x0 + 20; x < x0 + 76; ++x) body += at(sheet, x, y)[0] < 240;
    for (int y = y0 + 2; y < y0 + 14; ++y)
      for (int x = x0 + 2; x < x0 + 40; ++x) text += at(sheet, x, y)[0] < 100;
    if (k < 5) {
      EXPECT_GT(body, 100) << "cell " << k;
      EXPECT_GT(text, 5) << "cell " << k << " timestamp";
    } else {
      EXPECT_EQ(text, 0) << "the sixth cell is empty";
    }
    int dark = 0;  // the mark's box is in no cell
    for (int y = y0; y < y0 + 95; ++y)
      for (int x = x0; x < x0 + 96; ++x)
        dark += at(sheet, x, y)[0] < 100 && at(sheet, x, y)[2] < 100;
    if (k == 5) {
      EXPECT_EQ(dark, 0) << "cell " << k;
    }
  }
  int mark = 0;  // but in the band under the grid, at the right
  for (uint32_t y = 2 * 96; y < sheet.height; ++y)
    for (uint32_t x = 2 * 96; x < sheet.width; ++x) mark += at(sheet, int(x), int(y))[0] < 100;
  EXPECT_GT(mark, 100);
}

TEST(TraceMap, PathsPassThroughEveryFramesJoints) {
  const body::Model& model = procedural_model();
  body::Motion motion = waving();
  TraceOptions o;
  o.size = 320;
  Picture trace = trace_map(device(), model, motion, o);
  ASSERT_EQ(trace.width, 320u);
  Camera camera = trace_camera(device(), model, motion, o);
  // The left wrist (drawn last but one) and the right wrist (drawn last) moved the most; check
  // that the right wrist's colour is found at or beside its projection in nearly every frame.
  const TracedJoint& right_wrist = kTracedJoints[4];
  int found = 0;
  for (int t = 0; t < motion.frames; ++t) {
    body::Posed<double> posed = body::lbs(model, motion.frame(model, t));
    const double* j = &posed.joints[3 * size_t(right_wrist.joint)];
    auto uv = camera.project({j[0], j[1], j[2]});
    bool hit = false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const uint8_t* p = at(trace, int(std::lround(uv[0])) + dx, int(std::lround(uv[1])) + dy);
        hit = hit || (std::abs(p[0] - right_wrist.rgb[0]) < 40 &&
                      std::abs(p[1] - right_wrist.rgb[1]) < 40 &&
                      std::abs(p[2] - right_wrist.rgb[2]) < 40);
      }
    found += hit;
  }
  EXPECT_GE(found, motion.frames - 2);
  EXPECT_THROW(trace_map(device(), model, motion, TraceOptions{320, 40}), std::invalid_argument);
}

}  // namespace
}  // namespace vkg::render
