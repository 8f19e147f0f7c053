#pragma once
// OpenPose keypoints for the render overlay: the first person of each `*_keypoints.json`
// file of a folder (files in name order, one per video frame), and drawing them. Only the
// fields the overlay needs are read (people[0]: pose_keypoints_2d BODY_25,
// hand_left/right_keypoints_2d 21 points, face_keypoints_2d 70 points); fitting/ has the full
// reader with person tracking.
#include <filesystem>
#include <vector>

#include "render/pictures.h"

namespace vkg::render {

struct OverlayPoints {
  std::vector<float> body, left_hand, right_hand, face;  // x, y, confidence triples
};

// Throws vkg::InputError naming the file and field for malformed JSON, wrong lengths or
// non-finite numbers; a file without people gives empty point lists.
OverlayPoints read_overlay_file(const std::filesystem::path& path);
// Every `*_keypoints.json` in the folder, in name order; none is an InputError.
std::vector<OverlayPoints> read_overlay_folder(const std::filesystem::path& folder);

// Draws the BODY_25 skeleton, the hands and the face points with confidence > 0.1.
void draw_keypoints(Picture& frame, const OverlayPoints& points);

}  // namespace vkg::render
