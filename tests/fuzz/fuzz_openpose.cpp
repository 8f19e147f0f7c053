// libFuzzer target: one OpenPose `*_keypoints.json` frame read, then tracked (alone and
// twice in a row, so the nearest-person step runs on the people it holds).
#include <cstdint>
#include <vector>

#include "fitting/openpose.h"
#include "io/error.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto path = vkg::fuzz::scratch_file(data, size, "_000000000000_keypoints.json");
  try {
    vkg::fitting::KeypointFrame frame = vkg::fitting::read_keypoint_file(path);
    std::vector<vkg::fitting::KeypointFrame> frames = {frame, frame};
    vkg::fitting::track_person(frames);
    if (!frame.people.empty()) vkg::fitting::track_person(frames, int(frame.people.size()) - 1);
  } catch (const vkg::InputError&) {
  }
  return 0;
}
