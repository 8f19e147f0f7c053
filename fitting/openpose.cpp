#include "fitting/openpose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <span>

#include "io/atomic_file.h"
#include "io/error.h"

namespace vkg::fitting {
namespace {

using nlohmann::json;

// One frame's JSON is kilobytes; parsed, JSON takes tens of times its size, and each person
// read takes 3.3 KB whatever the file spent on it ("{}" is one person), so both are bounded.
constexpr size_t kMaxFileBytes = size_t(64) << 20;
constexpr size_t kMaxPeople = 10000;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw InputError(file.string() + ": " + what);
}

// Fills `out` (3 x n values) from people[i][key]; an absent or empty array leaves zeros.
void read_points(const std::filesystem::path& file, const json& person, int index, const char* key,
                 std::span<double> out) {
  const std::string field = "people[" + std::to_string(index) + "]." + key;
  auto it = person.find(key);
  if (it == person.end() || it->is_null()) return;
  if (!it->is_array()) fail(file, field + ": expected an array of numbers");
  if (it->empty()) return;
  if (it->size() != out.size())
    fail(file, field + ": expected " + std::to_string(out.size()) + " values (" +
                   std::to_string(out.size() / 3) + " points x 3), got " +
                   std::to_string(it->size()));
  for (size_t i = 0; i < out.size(); ++i) {
    const json& v = (*it)[i];
    if (!v.is_number())
      fail(file, field + "[" + std::to_string(i) + "]: expected a number, got " + v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(file, field + "[" + std::to_string(i) + "]: not finite");
    if (i % 3 == 2 && x < 0)
      fail(file, field + "[" + std::to_string(i) + "]: negative confidence " + std::to_string(x));
    out[i] = x;
  }
}

// The frame number in `<anything><digits>_keypoints.json`, or -1.
long long frame_number(const std::string& name) {
  static const std::string suffix = "_keypoints.json";
  if (name.size() <= suffix.size() ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return -1;
  size_t end = name.size() - suffix.size(), begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(name[begin - 1]))) --begin;
  if (begin == end || end - begin > 17) return -1;
  return std::stoll(name.substr(begin, end - begin));
}

struct Box {
  double cx = 0, cy = 0, diagonal = 0, confidence = 0;
  int points = 0;
};

Box body_box(const PersonKeypoints& p) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  Box b;
  for (int k = 0; k < kBodyPoints; ++k) {
    const double c = p.body[3 * k + 2];
    if (c <= 0) continue;
    b.confidence += c;
    ++b.points;
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], p.body[3 * k + a]);
      hi[a] = std::max(hi[a], p.body[3 * k + a]);
    }
  }
  if (b.points == 0) return b;
  b.cx = (lo[0] + hi[0]) / 2;
  b.cy = (lo[1] + hi[1]) / 2;
  b.diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  return b;
}

double score(const PersonKeypoints& p) {
  const Box b = body_box(p);
  return b.confidence * std::max(b.diagonal, 1.0);
}

int best_scoring(const std::vector<PersonKeypoints>& people) {
  int best = 0;
  for (int i = 1; i < int(people.size()); ++i)
    if (score(people[i]) > score(people[best])) best = i;
  return best;
}

// Mean distance over the body points both detect, relative to the reference's size;
// infinity when they share none.
double track_distance(const PersonKeypoints& reference, const PersonKeypoints& candidate) {
  const double size = std::max(body_box(reference).diagonal, 1.0);
  double sum = 0;
  int shared = 0;
  for (int k = 0; k < kBodyPoints; ++k) {
    if (reference.body[3 * k + 2] <= 0 || candidate.body[3 * k + 2] <= 0) continue;
    sum += std::hypot(reference.body[3 * k] - candidate.body[3 * k],
                      reference.body[3 * k + 1] - candidate.body[3 * k + 1]);
    ++shared;
  }
  return shared ? sum / shared / size : std::numeric_limits<double>::infinity();
}

json points_json(std::span<const double> values) {
  json a = json::array();
  for (double v : values) a.push_back(v);
  return a;
}

}  // namespace

KeypointFrame read_keypoint_file(const std::filesystem::path& path) {
  KeypointFrame frame;
  frame.file = path;
  frame.number = frame_number(path.filename().string());
  const std::string text = io::read_file(path, kMaxFileBytes);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    fail(path, std::string("malformed JSON (") + e.what() + ")");
  }
  if (!doc.is_object()) fail(path, "expected a JSON object with a 'people' array");
  auto people = doc.find("people");
  if (people == doc.end()) fail(path, "missing key 'people'");
  if (!people->is_array()) fail(path, "'people': expected an array");
  if (people->size() > kMaxPeople)
    fail(path, "'people' holds " + std::to_string(people->size()) + " entries, more than the " +
                   std::to_string(kMaxPeople) + " one frame can have");
  for (size_t i = 0; i < people->size(); ++i) {
    const json& person = (*people)[i];
    if (!person.is_object()) fail(path, "people[" + std::to_string(i) + "]: expected an object");
    PersonKeypoints p;
    read_points(path, person, int(i), "pose_keypoints_2d", p.body);
    read_points(path, person, int(i), "hand_left_keypoints_2d", p.left_hand);
    read_points(path, person, int(i), "hand_right_keypoints_2d", p.right_hand);
    read_points(path, person, int(i), "face_keypoints_2d", p.face);
    frame.people.push_back(p);
  }
  return frame;
}

std::vector<KeypointFrame> read_keypoint_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw InputError(folder.string() + ": not a folder of OpenPose *_keypoints.json files");
  std::map<long long, std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 15 || name.compare(name.size() - 15, 15, "_keypoints.json") != 0) continue;
    const long long n = frame_number(name);
    if (n < 0) fail(entry.path(), "no frame number before '_keypoints.json' in the name");
    auto [it, added] = files.emplace(n, entry.path());
    if (!added)
      fail(entry.path(),
           "frame number " + std::to_string(n) + " also used by " + it->second.filename().string());
  }
  if (files.empty()) throw InputError(folder.string() + ": no *_keypoints.json files");
  std::vector<KeypointFrame> frames;
  frames.reserve(files.size());
  for (const auto& [n, path] : files) frames.push_back(read_keypoint_file(path));
  return frames;
}

std::vector<PersonKeypoints> track_person(const std::vector<KeypointFrame>& frames,
                                          int first_person) {
  std::vector<PersonKeypoints> track;
  const PersonKeypoints* last = nullptr;
  for (const KeypointFrame& f : frames) {
    if (f.people.empty()) {
      track.emplace_back();
      continue;
    }
    int chosen;
    if (!last) {
      if (first_person >= int(f.people.size()))
        fail(f.file, "--person " + std::to_string(first_person) + " asked for, but the first " +
                         "frame with people has " + std::to_string(f.people.size()));
      chosen = first_person >= 0 ? first_person : best_scoring(f.people);
    } else {
      chosen = -1;
      double nearest = std::numeric_limits<double>::infinity();
      for (int i = 0; i < int(f.people.size()); ++i) {
        const double d = track_distance(*last, f.people[i]);
        if (d < nearest) nearest = d, chosen = i;
      }
      if (chosen < 0) chosen = best_scoring(f.people);
    }
    track.push_back(f.people[chosen]);
    if (body_box(track.back()).points > 0) last = &f.people[chosen];
  }
  return track;
}

std::vector<PersonKeypoints> read_keypoints(const std::filesystem::path& folder, int first_person) {
  return track_person(read_keypoint_folder(folder), first_person);
}

std::filesystem::path keypoint_file_name(const std::filesystem::path& folder,
                                         const std::string& stem, long long frame) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%012lld", frame);
  return folder / (stem + "_" + digits + "_keypoints.json");
}

void write_keypoint_file(const std::filesystem::path& path,
                         const std::vector<PersonKeypoints>& people) {
  json doc = {{"version", 1.3}, {"people", json::array()}};
  for (const PersonKeypoints& p : people)
    doc["people"].push_back({{"person_id", {-1}},
                             {"pose_keypoints_2d", points_json(p.body)},
                             {"face_keypoints_2d", points_json(p.face)},
                             {"hand_left_keypoints_2d", points_json(p.left_hand)},
                             {"hand_right_keypoints_2d", points_json(p.right_hand)},
                             {"pose_keypoints_3d", json::array()},
                             {"face_keypoints_3d", json::array()},
                             {"hand_left_keypoints_3d", json::array()},
                             {"hand_right_keypoints_3d", json::array()}});
  const std::string text = doc.dump();
  io::write_file_atomic(path, [&text](std::ostream& out) { out << text << '\n'; });
}

}  // namespace vkg::fitting
