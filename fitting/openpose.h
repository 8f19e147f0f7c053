#pragma once
// OpenPose keypoint JSON (one `*_keypoints.json` per frame, docs/references.md "OpenPose"): reading
// a folder of them into one person's track, and writing them (for synthetic keypoints).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace vkg::fitting {

inline constexpr int kBodyPoints = 25;  // BODY_25
inline constexpr int kHandPoints = 21;
inline constexpr int kFacePoints = 70;  // 68 landmarks + 2 pupils

// One person in one frame: x, y (pixels) and confidence per point. A missing detection is
// (0, 0, 0), as OpenPose writes it.
struct PersonKeypoints {
  std::array<double, 3 * kBodyPoints> body{};
  std::array<double, 3 * kHandPoints> left_hand{};
  std::array<double, 3 * kHandPoints> right_hand{};
  std::array<double, 3 * kFacePoints> face{};
};

// One file: its frame number and every person in it.
struct KeypointFrame {
  std::filesystem::path file;
  long long number = 0;
  std::vector<PersonKeypoints> people;
};

// Parses one OpenPose JSON file. Empty or missing hand/face arrays give zero confidence; an
// array of the wrong length, a non-number, a non-finite value, a negative confidence or
// malformed JSON is a vkg::InputError naming the file and the field.
KeypointFrame read_keypoint_file(const std::filesystem::path& path);

// The `*_keypoints.json` files of a folder, ordered by the frame number in the name (the
// last run of digits before `_keypoints.json`). A folder without any, a name without a
// number or two files with one number are InputErrors.
std::vector<KeypointFrame> read_keypoint_folder(const std::filesystem::path& folder);

// One person per frame, tracked: the first frame with people starts at people[first_person]
// (or, when first_person < 0, at the best-scoring person: summed body confidence times the
// diagonal of the confident points' box); every later frame takes the person whose body is
// nearest to the last one taken (mean distance of the points both see, relative to the
// track's size), falling back to the best score when none shares a point. A frame without
// people gives an all-zero person (no detection). first_person past the first frame's
// people is an InputError.
std::vector<PersonKeypoints> track_person(const std::vector<KeypointFrame>& frames,
                                          int first_person = -1);

// Reads and tracks in one go.
std::vector<PersonKeypoints> read_keypoints(const std::filesystem::path& folder,
                                            int first_person = -1);

// `<folder>/<stem>_<frame, 12 digits>_keypoints.json`, as OpenPose names its output.
std::filesystem::path keypoint_file_name(const std::filesystem::path& folder,
                                         const std::string& stem, long long frame);

// Writes one frame with the given people (OpenPose 1.3 layout, 2D arrays filled, the 3D
// arrays empty), atomically.
void write_keypoint_file(const std::filesystem::path& path,
                         const std::vector<PersonKeypoints>& people);

}  // namespace vkg::fitting
