#include "audio/clock.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vkg::audio {
namespace {

int64_t samples_for(double seconds, int rate) {
  return std::llround(seconds * rate);
}

TEST(Clock, FrameCountIsRoundedDurationTimesFps) {
  for (int rate : {8000, 16000, 44100, 48000}) {
    SCOPED_TRACE(rate);
    EXPECT_EQ(Clock(30, rate, samples_for(1.0, rate)).frames(), 30);
    EXPECT_EQ(Clock(30, rate, samples_for(1.033, rate)).frames(), 31);  // 30.99
    EXPECT_EQ(Clock(30, rate, samples_for(0.01, rate)).frames(), 0);    // 0.3
    EXPECT_EQ(Clock(30, rate, samples_for(60.0, rate)).frames(), 1800);
    EXPECT_EQ(Clock(25, rate, samples_for(1.033, rate)).frames(), 26);  // 25.825
  }
}

TEST(Clock, HalfAFrameRoundsUp) {
  // 800 samples at 48 kHz are exactly half a frame at 30 fps.
  EXPECT_EQ(Clock(30, 48000, 800).frames(), 1);
  EXPECT_EQ(Clock(30, 48000, 799).frames(), 0);
  EXPECT_EQ(Clock(30, 48000, 2400).frames(), 2);  // 1.5 frames
}

TEST(Clock, FrameRangesPartitionTheClip) {
  struct Case {
    double fps;
    double rate;
    int64_t samples;
  };
  for (Case c : {Case{30, 16000, 16528}, Case{30, 44100, 44100}, Case{29.97, 48000, 100000},
                 Case{30, 22050, 22050 * 3 + 17}, Case{30, 16000, 16000 + 100}}) {
    SCOPED_TRACE(c.samples);
    Clock clock(c.fps, c.rate, c.samples);
    int64_t expected_begin = 0;
    for (int64_t t = 0; t < clock.frames(); ++t) {
      SampleRange r = clock.samples(t);
      EXPECT_EQ(r.begin, expected_begin);
      EXPECT_EQ(r.begin, std::llround(t * c.rate / c.fps));
      EXPECT_GT(r.size(), 0);
      expected_begin = r.end;
    }
    EXPECT_EQ(expected_begin, c.samples);
  }
}

TEST(Clock, FrameInstantIsFrameOverFps) {
  Clock clock(30, 16000, 16000);
  EXPECT_DOUBLE_EQ(clock.time(0), 0.0);
  EXPECT_DOUBLE_EQ(clock.time(15), 0.5);
  EXPECT_DOUBLE_EQ(clock.duration(), 1.0);
  // Frame 1 starts at 1/30 s = 533.33 samples.
  EXPECT_EQ(clock.samples(1).begin, 533);
}

TEST(Clock, NonIntegerSourceRates) {
  // A feature track of 51 frames at 50 fps lasts 1.02 s: 30.6 video frames.
  EXPECT_EQ(Clock(30, 50, 51).frames(), 31);
  EXPECT_EQ(Clock(30, 50, 0).frames(), 0);
}

TEST(Clock, RejectsBadArguments) {
  EXPECT_THROW(Clock(0, 16000, 10), std::invalid_argument);
  EXPECT_THROW(Clock(-30, 16000, 10), std::invalid_argument);
  EXPECT_THROW(Clock(NAN, 16000, 10), std::invalid_argument);
  EXPECT_THROW(Clock(30, 0, 10), std::invalid_argument);
  EXPECT_THROW(Clock(30, 16000, -1), std::invalid_argument);
  Clock clock(30, 16000, 16000);
  EXPECT_THROW(clock.samples(30), std::out_of_range);
  EXPECT_THROW(clock.samples(-1), std::out_of_range);
}

}  // namespace
}  // namespace vkg::audio
