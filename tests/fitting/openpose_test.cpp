// The OpenPose reader on well-formed, partial, multi-person and malformed folders, and the
// writer's round trip.
#include "fitting/openpose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "io/error.h"

namespace vkg::fitting {
namespace {

namespace fs = std::filesystem;

class OpenPoseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vkg_openpose_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

// A person whose body points are a w x h box at (x, y), every point seen with confidence c.
PersonKeypoints person_at(double x, double y, double size, double c) {
  PersonKeypoints p;
  for (int k = 0; k < kBodyPoints; ++k) {
    p.body[3 * k] = x + size * (k % 5) / 4.0;
    p.body[3 * k + 1] = y + size * (k / 5) / 4.0;
    p.body[3 * k + 2] = c;
  }
  return p;
}

std::string numbers(int count, double value) {
  std::ostringstream s;
  s << '[';
  for (int i = 0; i < count; ++i) s << (i ? "," : "") << value;
  s << ']';
  return s.str();
}

void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    for (const auto& part : parts) EXPECT_THAT(e.what(), ::testing::HasSubstr(part));
  }
}

TEST_F(OpenPoseTest, OrdersFilesByTheFrameNumberInTheName) {
  for (int n : {10, 2, 1})
    write_keypoint_file(keypoint_file_name(dir_, "clip", n), {person_at(n, 0, 50, 0.8)});
  write("notes.txt", "not keypoints");
  const auto frames = read_keypoint_folder(dir_);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].number, 1);
  EXPECT_EQ(frames[1].number, 2);
  EXPECT_EQ(frames[2].number, 10);
  EXPECT_EQ(frames[2].people.at(0).body[0], 10.0);
  EXPECT_EQ(keypoint_file_name(dir_, "clip", 7).filename(), "clip_000000000007_keypoints.json");
}

TEST_F(OpenPoseTest, WriterRoundTrips) {
  PersonKeypoints p = person_at(100.25, 200.5, 80, 0.75);
  for (int i = 0; i < 3 * kHandPoints; ++i) p.left_hand[i] = 0.5 * i, p.right_hand[i] = 0.25 * i;
  for (int i = 0; i < 3 * kFacePoints; ++i) p.face[i] = 0.125 * i;
  write_keypoint_file(keypoint_file_name(dir_, "x", 0), {p});
  const auto read = read_keypoints(dir_);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].body, p.body);
  EXPECT_EQ(read[0].left_hand, p.left_hand);
  EXPECT_EQ(read[0].right_hand, p.right_hand);
  EXPECT_EQ(read[0].face, p.face);
}

TEST_F(OpenPoseTest, MissingDetectionsAreZeroConfidence) {
  write("a_0_keypoints.json", R"({"version":1.3,"people":[]})");
  write("a_1_keypoints.json", R"({"people":[{"pose_keypoints_2d":)" + numbers(75, 0.5) +
                                  R"(,"hand_left_keypoints_2d":[],"face_keypoints_2d":null}]})");
  const auto track = read_keypoints(dir_);
  ASSERT_EQ(track.size(), 2u);
  for (double v : track[0].body) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(track[1].body[2], 0.5);
  for (double v : track[1].left_hand) EXPECT_EQ(v, 0.0);
  for (double v : track[1].right_hand) EXPECT_EQ(v, 0.0);
  for (double v : track[1].face) EXPECT_EQ(v, 0.0);
}

TEST_F(OpenPoseTest, KeepsTheLargestMostConfidentPersonAcrossFrames) {
  const PersonKeypoints big = person_at(100, 100, 400, 0.9), small = person_at(700, 100, 100, 0.9);
  write_keypoint_file(keypoint_file_name(dir_, "v", 0), {small, big});
  // Next frame: listed the other way round, both moved a little.
  write_keypoint_file(keypoint_file_name(dir_, "v", 1),
                      {person_at(110, 100, 400, 0.6), person_at(690, 100, 100, 0.95)});
  write_keypoint_file(keypoint_file_name(dir_, "v", 2), {});
  write_keypoint_file(keypoint_file_name(dir_, "v", 3),
                      {person_at(680, 100, 100, 0.9), person_at(120, 100, 400, 0.9)});
  const auto track = read_keypoints(dir_);
  ASSERT_EQ(track.size(), 4u);
  EXPECT_EQ(track[0].body[0], 100.0);
  EXPECT_EQ(track[1].body[0], 110.0);
  EXPECT_EQ(track[2].body[2], 0.0);
  EXPECT_EQ(track[3].body[0], 120.0);
  const auto other = read_keypoints(dir_, 0);  // --person 0: the small one, followed
  EXPECT_EQ(other[0].body[0], 700.0);
  EXPECT_EQ(other[1].body[0], 690.0);
  EXPECT_EQ(other[3].body[0], 680.0);
  expect_input_error([&] { read_keypoints(dir_, 2); },
                     {"v_000000000000_keypoints.json", "--person 2"});
}

TEST_F(OpenPoseTest, MalformedFilesAreErrorsNamingTheFileAndField) {
  struct Case {
    std::string text;
    std::vector<std::string> message;
  };
  const std::string body = numbers(75, 1.0);
  const std::vector<Case> cases = {
      {"", {"malformed JSON"}},
      {R"({"people":[{"pose_keypoints_2d":[1,2,3)", {"malformed JSON"}},  // truncated
      {R"({"people":[{"pose_keypoints_2d":[NaN,1,1]}]})", {"malformed JSON"}},
      {R"([1,2,3])", {"expected a JSON object"}},
      {R"({"version":1.3})", {"missing key 'people'"}},
      {R"({"people":{}})", {"'people': expected an array"}},
      {R"({"people":[3]})", {"people[0]: expected an object"}},
      {R"({"people":[{"pose_keypoints_2d":[1,2,3]}]})",
       {"people[0].pose_keypoints_2d", "expected 75 values", "got 3"}},
      {R"({"people":[{"pose_keypoints_2d":)" + body + R"(,"hand_right_keypoints_2d":)" +
           numbers(62, 1.0) + "}]}",
       {"people[0].hand_right_keypoints_2d", "expected 63 values"}},
      {R"({"people":[{"face_keypoints_2d":)" + numbers(209, 1.0) + "}]}",
       {"people[0].face_keypoints_2d", "expected 210 values"}},
      {R"({"people":[{"pose_keypoints_2d":[null,)" + numbers(74, 1.0).substr(1) + "}]}",
       {"people[0].pose_keypoints_2d[0]", "expected a number"}},
      {R"({"people":[{"pose_keypoints_2d":"abc"}]})", {"pose_keypoints_2d", "expected an array"}},
      {R"({"people":[{"pose_keypoints_2d":[1,1,-1,)" + numbers(72, 1.0).substr(1) + "}]}",
       {"pose_keypoints_2d[2]", "negative confidence"}},
      {R"({"people":[{"pose_keypoints_2d":[1e999,)" + numbers(74, 1.0).substr(1) + "}]}",
       {"malformed JSON", "1e999"}},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].text.substr(0, 60));
    const fs::path file = write("bad" + std::to_string(i) + "_0_keypoints.json", cases[i].text);
    std::vector<std::string> parts = cases[i].message;
    parts.push_back(file.filename().string());
    expect_input_error([&] { read_keypoint_file(file); }, parts);
  }
}

// "{}" is a person of 3.3 KB once read: a 64 MB file of them would ask for 70 GB.
TEST_F(OpenPoseTest, AFrameOfMorePeopleThanAnyImageHoldsIsAnError) {
  auto people = [](int count) {
    std::string text = R"({"people":[)";
    for (int i = 0; i < count; ++i) text += i ? ",{}" : "{}";
    return text + "]}";
  };
  EXPECT_EQ(read_keypoint_file(write("many_0_keypoints.json", people(10000))).people.size(),
            10000u);
  expect_input_error([&] { read_keypoint_file(write("crowd_0_keypoints.json", people(10001))); },
                     {"crowd_0_keypoints.json", "'people' holds 10001 entries", "10000"});
}

TEST_F(OpenPoseTest, BadFoldersAreErrors) {
  expect_input_error([&] { read_keypoint_folder(dir_ / "absent"); }, {"absent", "not a folder"});
  expect_input_error([&] { read_keypoint_folder(dir_); }, {"no *_keypoints.json files"});
  write("clip_keypoints.json", R"({"people":[]})");
  expect_input_error([&] { read_keypoint_folder(dir_); },
                     {"clip_keypoints.json", "no frame number"});
  fs::remove(dir_ / "clip_keypoints.json");
  write("a_3_keypoints.json", R"({"people":[]})");
  write("b_003_keypoints.json", R"({"people":[]})");
  expect_input_error([&] { read_keypoint_folder(dir_); }, {"frame number 3 also used by"});
}

}  // namespace
}  // namespace vkg::fitting
